# SPDX-License-Identifier: MIT
# Stage 9: verification of quad meshes and integer-grid maps (`rmiq check`).
rmiq_add_stage(verify
  SOURCES bvh.cpp quad_check.cpp map_check.cpp reference_surface.cpp report_json.cpp
  DEPS rmiq_mesh nlohmann_json::nlohmann_json Threads::Threads)
