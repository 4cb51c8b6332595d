# SPDX-License-Identifier: MIT
# One test executable per stage folder (tests/<stage>/), all registered with ctest.
include(GoogleTest)
add_library(rmiq_test_support INTERFACE)
target_include_directories(rmiq_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rmiq_test_support INTERFACE rmiq GTest::gtest GTest::gtest_main rmiq_warnings)
# Tests that read ../shared find it next to the checkout; they skip when it is absent.
get_filename_component(RMIQ_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
target_compile_definitions(rmiq_test_support INTERFACE RMIQ_SHARED_DIR="${RMIQ_SHARED_DIR}"
                                                       RMIQ_BINARY_DIR="${PROJECT_BINARY_DIR}")
foreach(stage IN LISTS RMIQ_STAGES ITEMS cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
# The Python module's tests (python/), when it is built.
if(TARGET rmiq_python)
  add_subdirectory(python)
endif()
