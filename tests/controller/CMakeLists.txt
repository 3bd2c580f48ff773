graspctl_test(controller_tests
  SOURCES hand_model_test.cpp kinematics_test.cpp controller_params_test.cpp grasp_plan_test.cpp
    contact_detector_test.cpp virtual_springs_test.cpp grasp_controller_test.cpp text_file_test.cpp
  DEPENDS graspctl::controller fmt::fmt
  # a property test of 3.4 s in Release and 398 s of wall time (about 110 s of CPU) under the
  # sanitizers at -O1: Release pass only, until its case count can be lowered there
  LONG VirtualSprings.EnergyNeverRisesUnderTheSpringNetworkAndDamping)

# its own program: the allocation counter replaces the global operator new
graspctl_test(controller_alloc_tests
  SOURCES alloc_test.cpp
  DEPENDS graspctl::controller graspctl_allocation_counter)
