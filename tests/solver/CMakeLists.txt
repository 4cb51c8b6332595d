# SPDX-License-Identifier: MIT
set(RMIQ_SOLVER_TESTS test_qp.cpp test_nonnegative_qp.cpp test_active_set.cpp test_normal_matrix.cpp test_cholesky.cpp test_dense_cholesky.cpp)
if(RMIQ_HAVE_CHOLMOD)
  list(APPEND RMIQ_SOLVER_TESTS test_split_cholesky.cpp)
endif()
add_executable(test_solver ${RMIQ_SOLVER_TESTS})
target_link_libraries(test_solver PRIVATE rmiq_test_support)
gtest_discover_tests(test_solver DISCOVERY_TIMEOUT 60)
