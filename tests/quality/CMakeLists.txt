graspctl_test(quality_tests
  SOURCES convex_hull_test.cpp grasp_quality_test.cpp
  DEPENDS graspctl::quality)
