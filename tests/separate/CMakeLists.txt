# SPDX-License-Identifier: MIT
add_executable(test_separators test_separators.cpp)
target_link_libraries(test_separators PRIVATE rmiq_test_support)
gtest_discover_tests(test_separators DISCOVERY_TIMEOUT 60)
