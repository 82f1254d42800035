cmake_minimum_required(VERSION 3.16)
project(fire_livwo VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Robust LiDAR-inertial-visual-wheel-radar odometry for underground mines")

# Options default ON only when this is the top-level project, so that a parent project
# that add_subdirectory()s us does not build our tests and benchmarks.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FIRE_LIVWO_TOP_LEVEL ON)
else()
  set(FIRE_LIVWO_TOP_LEVEL OFF)
endif()
option(FIRE_LIVWO_BUILD_TESTS "Build the unit tests" ${FIRE_LIVWO_TOP_LEVEL})
option(FIRE_LIVWO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${FIRE_LIVWO_TOP_LEVEL})
option(FIRE_LIVWO_BUILD_EXAMPLES "Build the examples" ${FIRE_LIVWO_TOP_LEVEL})
option(FIRE_LIVWO_BUILD_TESTING_HELPERS "Build and install fire_livwo::testing (needs Ceres and GTest)"
       ${FIRE_LIVWO_TOP_LEVEL})
option(FIRE_LIVWO_WERROR "Treat warnings on fire_livwo's own targets as errors" OFF)
set(FIRE_LIVWO_DISABLE_MODULES "" CACHE STRING
    "Modules under src/ not to build, e.g. 'sim;io' (core, factors and testing are always built)")
set(FIRE_LIVWO_SANITIZE "" CACHE STRING
    "Sanitizers for fire_livwo's own targets, e.g. 'address,undefined' (empty: none)")
option(FIRE_LIVWO_FUZZ "Build the libFuzzer programs of tests/fuzz (clang; own targets get \
coverage instrumentation, and AddressSanitizer + UBSan unless FIRE_LIVWO_SANITIZE says otherwise)" OFF)
if(FIRE_LIVWO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "fire_livwo: FIRE_LIVWO_FUZZ=ON needs clang (libFuzzer), not "
                        "${CMAKE_CXX_COMPILER_ID}; scripts/fuzz.sh configures it")
  endif()
  if(NOT FIRE_LIVWO_SANITIZE)
    set(FIRE_LIVWO_SANITIZE "address,undefined")
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(FireLivwoTargets)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# --- version header, generated from project(VERSION) -------------------------------------
configure_file(cmake/version.hpp.in "${PROJECT_BINARY_DIR}/include/fire_livwo/version.hpp" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/include/fire_livwo/version.hpp"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/fire_livwo")

# --- modules ----------------------------------------------------------------------------
# core: SO(3), manifold states, the iterated ESKF, IMU model. Header-only, Eigen only.
fire_livwo_add_module(core HEADER_ONLY DEPENDS Eigen3::Eigen PACKAGES "Eigen3 3.3 NO_MODULE")
# factors: residual factors for the filter (header-only; heavier types stay out of core).
fire_livwo_add_module(factors HEADER_ONLY DEPENDS fire_livwo::core)

if(FIRE_LIVWO_BUILD_TESTS AND NOT FIRE_LIVWO_BUILD_TESTING_HELPERS)
  message(FATAL_ERROR "fire_livwo: FIRE_LIVWO_BUILD_TESTS=ON needs FIRE_LIVWO_BUILD_TESTING_HELPERS=ON "
                      "(the core and factor tests use fire_livwo::testing)")
endif()
if(FIRE_LIVWO_BUILD_TESTING_HELPERS)
  find_package(Ceres 2.0 REQUIRED)
  find_package(GTest REQUIRED)
  # testing: helpers that check a factor's Jacobians (numeric + Ceres Jet autodiff), installed
  # so that users test their own factors the same way.
  fire_livwo_add_module(testing HEADER_ONLY DEPENDS fire_livwo::core Ceres::ceres GTest::gtest
                        PACKAGES "Ceres 2.0" "GTest")
endif()

# Modules with heavier dependencies (map, sim, io, ...), one folder each under src/.
include(FireLivwoDependencies)
add_subdirectory(src)

# Umbrella target: everything that was built.
fire_livwo_add_umbrella()

# --- package export ---------------------------------------------------------------------
fire_livwo_install_package()

if(FIRE_LIVWO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)  # tests/fuzz too (its regression test; its fuzzers when FIRE_LIVWO_FUZZ)
elseif(FIRE_LIVWO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FIRE_LIVWO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(FIRE_LIVWO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
