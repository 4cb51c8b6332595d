# SPDX-License-Identifier: MIT
# The end-to-end remesher: stages 1-9 as one call.
rmiq_add_stage(remesh
  SOURCES remesh.cpp untangle.cpp report_json.cpp
  DEPS rmiq_miqp rmiq_refine rmiq_extract rmiq_verify)
