# SPDX-License-Identifier: MIT
# Stage 6: the integer problem (P2) on M_- by branch and bound, with the primal heuristic.
rmiq_add_stage(miqp
  SOURCES grid_problem.cpp relaxation.cpp warm_starts.cpp branch_and_bound.cpp separator_constraints.cpp
  DEPS rmiq_decimate rmiq_separate)
