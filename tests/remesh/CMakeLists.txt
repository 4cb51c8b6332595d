# SPDX-License-Identifier: MIT
add_executable(test_remesh test_remesh.cpp test_untangle.cpp)
target_link_libraries(test_remesh PRIVATE rmiq_test_support)
gtest_discover_tests(test_remesh DISCOVERY_TIMEOUT 60)
