# SPDX-License-Identifier: MIT
add_executable(test_decimate test_decimate.cpp test_overlay_e3.cpp)
target_link_libraries(test_decimate PRIVATE rmiq_test_support)
gtest_discover_tests(test_decimate DISCOVERY_TIMEOUT 60)
add_executable(bench_decimate bench_decimate.cpp)
target_link_libraries(bench_decimate PRIVATE rmiq rmiq_warnings)
