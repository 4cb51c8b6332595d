# SPDX-License-Identifier: MIT
add_executable(test_verify test_quad_check.cpp test_map_check.cpp test_bvh.cpp)
target_link_libraries(test_verify PRIVATE rmiq_test_support)
gtest_discover_tests(test_verify DISCOVERY_TIMEOUT 60)

# Cross-check against the independent checker when ../shared is there: build qmeval from its
# single source file into our build tree (shared/ is read-only), run both on every shared mesh.
if(EXISTS ${RMIQ_SHARED_DIR}/tools/qmeval/qmeval.cpp)
  add_executable(qmeval ${RMIQ_SHARED_DIR}/tools/qmeval/qmeval.cpp)
  target_link_libraries(qmeval PRIVATE Threads::Threads)
  set_target_properties(qmeval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
  add_executable(test_qmeval_agreement test_qmeval_agreement.cpp)
  target_link_libraries(test_qmeval_agreement PRIVATE rmiq_test_support)
  target_compile_definitions(test_qmeval_agreement PRIVATE
    QMEVAL_EXE="$<TARGET_FILE:qmeval>" RMIQ_EXE="$<TARGET_FILE:rmiq_tool>")
  add_dependencies(test_qmeval_agreement qmeval rmiq_tool)
  gtest_discover_tests(test_qmeval_agreement DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
