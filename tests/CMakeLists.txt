# Tests mirror the source tree: tests/<folder>/<unit>_test.cpp, one program per folder.
include(GoogleTest)

# running real programs (the graspctl binary, git, tmux, qemu) from tests
add_library(graspctl_test_support STATIC support/process.cpp)
target_include_directories(graspctl_test_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(graspctl_test_support PUBLIC
  GRASPCTL_BINARY="$<TARGET_FILE:graspctl>" GRASPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(graspctl_test_support PRIVATE graspctl_options)

graspctl_test(controller_tests
  SOURCES controller/hand_model_test.cpp
  DEPENDS graspctl::controller fmt::fmt)

graspctl_test(console_tests
  SOURCES console/cli_test.cpp
  DEPENDS graspctl_test_support
  LABELS integration)
add_dependencies(console_tests graspctl)
