# SPDX-License-Identifier: MIT
add_executable(test_field test_features.cpp test_cross_field.cpp test_cut_graph.cpp test_layout_solve.cpp
                          test_shared_meshes.cpp test_split_cones.cpp
                          test_smallest_eigenvector.cpp test_field_geometry.cpp)
target_link_libraries(test_field PRIVATE rmiq_test_support)
gtest_discover_tests(test_field DISCOVERY_TIMEOUT 60)
add_executable(bench_field bench_field.cpp)
target_link_libraries(bench_field PRIVATE rmiq_test_support)
