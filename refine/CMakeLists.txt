# SPDX-License-Identifier: MIT
# Stage 7: refinement of the integer-grid map with the integers fixed.
rmiq_add_stage(refine
  SOURCES refine.cpp
  DEPS rmiq_miqp)
