# SPDX-License-Identifier: MIT
# Stages 1-2: feature graph, smoothest cross field, matchings and cones, cut graph + chart layout.
set(RMIQ_FIELD_DEPS rmiq_mesh rmiq_solver Eigen3::Eigen)
if(RMIQ_HAVE_CHOLMOD)
  list(APPEND RMIQ_FIELD_DEPS rmiq_cholmod)
endif()
rmiq_add_stage(field
  SOURCES features.cpp field_geometry.cpp cross_field.cpp singularities.cpp cut_graph.cpp
          layout_check.cpp field_io.cpp smallest_eigenvector.cpp
  DEPS ${RMIQ_FIELD_DEPS})
if(RMIQ_HAVE_CHOLMOD)
  target_compile_definitions(rmiq_field PRIVATE RMIQ_HAVE_CHOLMOD=1)
endif()
