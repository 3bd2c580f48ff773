graspctl_test(console_tests
  SOURCES cli_test.cpp
  DEPENDS graspctl_test_support
  LABELS integration)
