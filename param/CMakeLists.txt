# SPDX-License-Identifier: MIT
# Stage 3: relaxed parametrization with orientation constraints, and the greedy baselines.
rmiq_add_stage(param
  SOURCES variables.cpp energy.cpp orientation.cpp relaxed.cpp rounding.cpp sizing.cpp local_sizing.cpp
  DEPS rmiq_field rmiq_solver)
