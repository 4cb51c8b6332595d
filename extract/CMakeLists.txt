# SPDX-License-Identifier: MIT
# Stage 8: quad mesh extraction from an integer-grid map (`rmiq extract`).
rmiq_add_stage(extract
  SOURCES sanitize.cpp grid_points.cpp cells.cpp fold_holes.cpp double_edges.cpp quad_squares.cpp grid_loops.cpp extract.cpp
  DEPS rmiq_mesh)
