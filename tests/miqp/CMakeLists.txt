# SPDX-License-Identifier: MIT
add_executable(test_miqp test_miqp.cpp test_warm_starts.cpp)
target_link_libraries(test_miqp PRIVATE rmiq_test_support)
gtest_discover_tests(test_miqp DISCOVERY_TIMEOUT 60)
