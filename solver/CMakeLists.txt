# SPDX-License-Identifier: MIT
# Continuous solvers: equality elimination, sparse Cholesky, convex QP (interior point).
set(RMIQ_SOLVER_DEPS rmiq_mesh Eigen3::Eigen Threads::Threads)
if(RMIQ_HAVE_CHOLMOD)
  list(APPEND RMIQ_SOLVER_DEPS rmiq_cholmod)
endif()
set(RMIQ_SOLVER_SOURCES elimination.cpp cholesky.cpp qp.cpp normal_matrix.cpp active_set.cpp fixing.cpp)
if(RMIQ_HAVE_CHOLMOD)
  list(APPEND RMIQ_SOLVER_SOURCES split_cholesky.cpp)
endif()
rmiq_add_stage(solver SOURCES ${RMIQ_SOLVER_SOURCES} DEPS ${RMIQ_SOLVER_DEPS})
if(RMIQ_HAVE_CHOLMOD)
  target_compile_definitions(rmiq_solver PRIVATE RMIQ_HAVE_CHOLMOD)
endif()
