graspctl_test(sim_tests
  SOURCES object_catalogue_test.cpp scene_test.cpp
  DEPENDS graspctl::sim fmt::fmt Threads::Threads)
