# SPDX-License-Identifier: MIT
# Stage 5: singularity separators, close cone pairs by straight unfolding (paper Sec. 3.3).
rmiq_add_stage(separate
  SOURCES separators.cpp
  DEPS rmiq_decimate)
