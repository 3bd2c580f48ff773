graspctl_test(protocol_tests
  SOURCES object_catalogue_test.cpp trial_script_test.cpp
  DEPENDS graspctl::protocol)
