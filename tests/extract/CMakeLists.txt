# SPDX-License-Identifier: MIT
add_executable(test_extract test_extract.cpp test_double_edges.cpp test_qex_suite.cpp)
target_link_libraries(test_extract PRIVATE rmiq_test_support)
gtest_discover_tests(test_extract DISCOVERY_TIMEOUT 60)
# The extraction benchmark (source in bench/, named for extraction; not a test).
add_executable(bench_extract ${PROJECT_SOURCE_DIR}/bench/bench_extract.cpp)
target_include_directories(bench_extract PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bench_extract PRIVATE rmiq_extract rmiq_warnings)
