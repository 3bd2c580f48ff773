graspctl_test(storage_tests
  SOURCES database_test.cpp trial_store_test.cpp output_guard_test.cpp runner_claims_test.cpp
  DEPENDS graspctl::storage graspctl_test_support graspctl_test_builders fmt::fmt
    SQLite::SQLite3)
# what the database records of trials that really ran (the simulation, the emulated real hand)
graspctl_test(storage_record_tests
  SOURCES trial_record_test.cpp
  DEPENDS graspctl::trials graspctl_test_support)
