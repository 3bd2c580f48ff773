graspctl_test(protocol_tests
  SOURCES object_catalogue_test.cpp object_catalogue_number_test.cpp trial_script_test.cpp
  DEPENDS graspctl::protocol fmt::fmt)
