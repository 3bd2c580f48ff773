graspctl_test(protocol_tests
  SOURCES object_catalogue_test.cpp
  DEPENDS graspctl::protocol)
