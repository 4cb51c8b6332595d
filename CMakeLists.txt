# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(rmiq VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RMIQ_SANITIZE "Build with AddressSanitizer and UBSan (debug test build)" OFF)
option(RMIQ_BUILD_TESTS "Build the GoogleTest suite" ON)

include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)

# One folder per pipeline stage; each defines a library target rmiq_<stage>.
# The order is the dependency order: a stage only links to the ones before it.
set(RMIQ_STAGES mesh verify solver field param decimate separate miqp refine extract remesh)
# For work in progress: -DRMIQ_EXCLUDE_STAGES="field;extract" builds without those folders.
set(RMIQ_EXCLUDE_STAGES "" CACHE STRING "Stage folders to leave out of the build")
list(REMOVE_ITEM RMIQ_STAGES ${RMIQ_EXCLUDE_STAGES})
add_library(rmiq INTERFACE)
foreach(stage IN LISTS RMIQ_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
    target_link_libraries(rmiq INTERFACE rmiq_${stage})
  endif()
endforeach()

add_subdirectory(cli)
add_subdirectory(bench)

if(RMIQ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
