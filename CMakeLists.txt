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
# The integer search's dense kernels (Eigen: the active set's Householder updates, the low-rank
# interior point) are compiled for baseline x86-64 (SSE2) otherwise; with AVX2/FMA they run
# 2-3x faster (botijo edge-rel 0.2, miqp stage: 1.0-1.4 -> 0.45-0.5 s). scripts/setup turns it
# on; a binary for other machines needs it OFF. No contraction into FMA in our own scalar
# code: the filters of the exact predicates assume separately rounded products.
option(RMIQ_NATIVE "Optimise for the CPU of the building machine (-march=native)" OFF)
if(RMIQ_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native RMIQ_HAVE_MARCH_NATIVE)
  if(RMIQ_HAVE_MARCH_NATIVE)
    add_compile_options(-march=native -ffp-contract=off)
  else()
    message(WARNING "RMIQ_NATIVE: the compiler does not accept -march=native; building for the baseline")
  endif()
endif()

# The Python module (python/, Debian pybind11-dev): the libraries are then compiled
# position-independent so they link into it.
option(RMIQ_PYTHON "Build the Python module rmiq (pybind11), when pybind11 is found" ON)
if(RMIQ_PYTHON)
  # Debian's interpreter (the one python3-numpy is for), not one earlier on PATH, unless given.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    # Without it, -fPIC lets GCC assume any global function may be interposed at load time, so
    # it stops inlining them within their own file.
    include(CheckCXXCompilerFlag)
    check_cxx_compiler_flag(-fno-semantic-interposition RMIQ_HAVE_NO_SEMANTIC_INTERPOSITION)
    if(RMIQ_HAVE_NO_SEMANTIC_INTERPOSITION)
      add_compile_options(-fno-semantic-interposition)
    endif()
  else()
    message(STATUS "pybind11 not found: no Python module (apt-get install pybind11-dev)")
  endif()
endif()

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
if(RMIQ_PYTHON AND pybind11_FOUND)
  add_subdirectory(python)
endif()

if(RMIQ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
