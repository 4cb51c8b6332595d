# SPDX-License-Identifier: MIT
# All dependencies are Debian packages; scripts/setup installs them.
# A missing one stops the configure step with the package to install.
macro(rmiq_require found pkg)
  if(NOT ${found})
    message(FATAL_ERROR "rmiq: missing dependency; run scripts/setup or: apt-get install ${pkg}")
  endif()
endmacro()

find_package(Eigen3 3.3 NO_MODULE QUIET)
rmiq_require(Eigen3_FOUND libeigen3-dev)
find_package(nlohmann_json 3 QUIET)
rmiq_require(nlohmann_json_FOUND nlohmann-json3-dev)
find_package(CLI11 QUIET)
rmiq_require(CLI11_FOUND libcli11-dev)
find_package(Threads REQUIRED)

find_path(GMP_INCLUDE_DIR gmpxx.h)
find_library(GMP_LIBRARY gmp)
find_library(GMPXX_LIBRARY gmpxx)
if(GMP_INCLUDE_DIR AND GMP_LIBRARY AND GMPXX_LIBRARY)
  set(GMP_FOUND TRUE)
endif()
rmiq_require(GMP_FOUND libgmp-dev)
add_library(rmiq_gmp INTERFACE)
target_include_directories(rmiq_gmp SYSTEM INTERFACE ${GMP_INCLUDE_DIR})
target_link_libraries(rmiq_gmp INTERFACE ${GMPXX_LIBRARY} ${GMP_LIBRARY})

# SuiteSparse 5.x ships no CMake config on Debian: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY)
  add_library(rmiq_cholmod INTERFACE)
  target_include_directories(rmiq_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(rmiq_cholmod INTERFACE ${CHOLMOD_LIBRARY})
  set(RMIQ_HAVE_CHOLMOD TRUE)
endif()

# LAPACK (Debian liblapack-dev; OpenBLAS's at run time when installed) for the dense
# Cholesky of the interior point (solver/dense_cholesky.h); Eigen's LLT without it.
find_package(LAPACK QUIET)
if(LAPACK_FOUND)
  set(RMIQ_HAVE_LAPACK TRUE)
endif()

if(RMIQ_BUILD_TESTS)
  find_package(GTest QUIET)
  rmiq_require(GTest_FOUND libgtest-dev)
endif()
