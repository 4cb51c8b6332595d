# SPDX-License-Identifier: MIT
# The `rmiq` command-line tool: a thin front end over the stage libraries.
add_library(rmiq_cli STATIC cmd_example.cpp cmd_info.cpp cmd_check.cpp cmd_tri2quad.cpp cmd_field.cpp cmd_extract.cpp cmd_param.cpp cmd_remesh.cpp field_stages.cpp stage_log.cpp)
target_link_libraries(rmiq_cli PUBLIC rmiq CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE rmiq_warnings)
add_executable(rmiq_tool main.cpp)
set_target_properties(rmiq_tool PROPERTIES OUTPUT_NAME rmiq)
target_link_libraries(rmiq_tool PRIVATE rmiq_cli rmiq_warnings ${CMAKE_DL_LIBS})
install(TARGETS rmiq_tool RUNTIME DESTINATION bin)
