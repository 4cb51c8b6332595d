# SPDX-License-Identifier: MIT
# Stage 4: decimation in parameter space, integer-critical splits, the map back, E4, the full overlay and E3.
rmiq_add_stage(decimate
  SOURCES decimate.cpp locate.cpp energy.cpp overlay.cpp energy_e3.cpp
  DEPS rmiq_param)
