graspctl_test(controller_tests
  SOURCES hand_model_test.cpp
  DEPENDS graspctl::controller fmt::fmt)
