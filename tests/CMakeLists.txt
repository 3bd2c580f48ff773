# Tests mirror the source tree: tests/<folder>/ holds the tests of <folder>/, one GoogleTest
# program per folder, registered through graspctl_test() (cmake/GraspctlHelpers.cmake).
include(GoogleTest)

# the precompiled header of every test program (GRASPCTL_TEST_PCH, cmake/GraspctlHelpers.cmake):
# built with the options of the test programs and no compile definitions of its own, so that the
# definitions a program adds (paths to the binary and the data) do not invalidate it
if(GRASPCTL_TEST_PCH)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp" "// the precompiled header's own unit\n")
  add_library(graspctl_test_pch OBJECT "${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp")
  target_link_libraries(graspctl_test_pch PRIVATE graspctl_test_options GTest::gtest GTest::gmock
    Eigen3::Eigen nlohmann_json::nlohmann_json)
  target_precompile_headers(graspctl_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>
    <Eigen/Dense> <nlohmann/json.hpp> <algorithm> <filesystem> <fstream> <map> <string>
    <vector>)
endif()

# running real programs (the graspctl binary, git, tmux, qemu) from tests, and the shared fixtures
add_subdirectory(support)
add_library(graspctl_test_support STATIC support/process.cpp)
target_include_directories(graspctl_test_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(graspctl_test_support PUBLIC
  GRASPCTL_BINARY="$<TARGET_FILE:graspctl>" GRASPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(graspctl_test_support PUBLIC graspctl_test_fixtures
  PRIVATE graspctl_test_options)
add_dependencies(graspctl_test_support graspctl)
# builders of stored campaigns, trials and results, for tests that write a database directly
# (here, not in support/: it needs GoogleTest, which a build without the tests does not find)
add_library(graspctl_test_builders STATIC support/trial_builders.cpp)
target_include_directories(graspctl_test_builders PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(graspctl_test_builders PUBLIC graspctl::storage
  PRIVATE GTest::gtest SQLite::SQLite3 graspctl_test_options)

foreach(folder controller quality protocol sim drivers storage render trials console reliability cluster)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt")
    add_subdirectory(${folder})
  endif()
endforeach()

# the libFuzzer targets (clang only; cmake/GraspctlSanitizers.cmake)
if(GRASPCTL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
