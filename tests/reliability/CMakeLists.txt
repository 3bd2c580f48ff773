# The crash and fault suite and the table of bad inputs: the real graspctl binary on real database
# files, killed, signalled, run twice at once, given damaged files and bad input
# (docs/reliability.md says what each test shows).
add_library(graspctl_reliability_child STATIC child.cpp)
target_link_libraries(graspctl_reliability_child PUBLIC graspctl_test_support
  PRIVATE graspctl_test_options fmt::fmt SQLite::SQLite3)
graspctl_test(reliability_tests
  SOURCES crash_test.cpp concurrency_test.cpp signal_test.cpp storage_fault_test.cpp
    bad_input_test.cpp output_path_test.cpp
  DEPENDS graspctl_reliability_child graspctl::storage fmt::fmt
  LABELS reliability
  # twenty kills in a row (of a campaign, a migration, an export), campaigns side by side and a
  # run under an address-space limit (which the sanitizers cannot start within):
  # graspctl started again and again (Release pass only)
  LONG Crash.TwentyKills* Concurrency.* MemoryLimit.*)
