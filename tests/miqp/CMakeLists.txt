# SPDX-License-Identifier: MIT
add_executable(test_miqp test_miqp.cpp)
target_link_libraries(test_miqp PRIVATE rmiq_test_support)
gtest_discover_tests(test_miqp DISCOVERY_TIMEOUT 60)
