cmake_minimum_required(VERSION 3.25)
project(graspctl VERSION 0.1.0 LANGUAGES C CXX
  DESCRIPTION "Operator console and trial manager for adaptive compliant grasping")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPCTL_BUILD_TESTS "Build the test suite" ON)
option(GRASPCTL_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(GRASPCTL_WERROR "Treat compiler warnings as errors" OFF)
option(GRASPCTL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPCTL_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GraspctlSanitizers)
include(GraspctlHelpers)
include(GraspctlDependencies)
include(GraspctlVersion)

# where the shipped data (hand models, object catalogue, presets) lives, for the build tree
set(GRASPCTL_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# bottom to top: every folder depends only on the ones listed before it
add_subdirectory(controller)
add_subdirectory(quality)
add_subdirectory(protocol)
add_subdirectory(sim)
add_subdirectory(drivers)
add_subdirectory(storage)
add_subdirectory(render)
add_subdirectory(trials)
add_subdirectory(console)
add_subdirectory(cluster)

if(GRASPCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPCTL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(GraspctlLint)
