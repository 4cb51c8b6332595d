# SPDX-License-Identifier: MIT
add_executable(test_solver test_qp.cpp test_normal_matrix.cpp test_cholesky.cpp)
target_link_libraries(test_solver PRIVATE rmiq_test_support)
gtest_discover_tests(test_solver DISCOVERY_TIMEOUT 60)
