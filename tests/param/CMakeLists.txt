# SPDX-License-Identifier: MIT
add_executable(test_param test_param.cpp test_local_sizing.cpp)
target_link_libraries(test_param PRIVATE rmiq_test_support)
gtest_discover_tests(test_param DISCOVERY_TIMEOUT 60)
