graspctl_test(controller_tests
  SOURCES hand_model_test.cpp kinematics_test.cpp controller_params_test.cpp grasp_plan_test.cpp
    approach_clearance_test.cpp
    contact_detector_test.cpp virtual_springs_test.cpp grasp_controller_test.cpp text_file_test.cpp
    output_file_test.cpp hand_model_number_test.cpp
  DEPENDS graspctl::controller graspctl::protocol fmt::fmt
  # 100,000 control cycles of one grasp, a count the property scale does not lower (Release pass
  # only)
  LONG GraspController.NoFalseContactInFreeMotion)

# its own program: the allocation counter replaces the global operator new
graspctl_test(controller_alloc_tests
  SOURCES alloc_test.cpp
  DEPENDS graspctl::controller graspctl::protocol graspctl_allocation_counter)
