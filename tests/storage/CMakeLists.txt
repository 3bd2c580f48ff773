graspctl_test(storage_tests
  SOURCES trial_store_test.cpp
  DEPENDS graspctl::storage graspctl_test_support fmt::fmt SQLite::SQLite3)
