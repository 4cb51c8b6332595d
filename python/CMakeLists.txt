# SPDX-License-Identifier: MIT
# The Python module `rmiq` (import rmiq): build/python/rmiq.cpython-*.so; PYTHONPATH=build/python.
# NO_EXTRAS: no link-time optimisation or stripping (the same code as the command line). It
# links rmiq_cli for the stage log of the report (cli/stage_log.h).
pybind11_add_module(rmiq_python MODULE NO_EXTRAS rmiq_module.cpp)
set_target_properties(rmiq_python PROPERTIES OUTPUT_NAME rmiq)
target_link_libraries(rmiq_python PRIVATE rmiq rmiq_cli nlohmann_json::nlohmann_json rmiq_warnings)
# `cmake --install build` (prefix /usr/local by default): Debian's python3 looks in
# <prefix>/lib/python3/dist-packages.
set(RMIQ_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS rmiq_python LIBRARY DESTINATION ${RMIQ_PYTHON_INSTALL_DIR})
