# The controller: hand model, state and backend interface, kinematics, dynamics, contact
# detection, the virtual spring framework and the grasp state machine. Knows nothing of ODE or CAN.
graspctl_library(controller
  SOURCES hand_model.cpp hand_state.cpp grasp_types.cpp kinematics.cpp dynamics.cpp grasp_plan.cpp approach_clearance.cpp
    controller_params.cpp contact_detector.cpp virtual_springs.cpp impedance.cpp
    grasp_controller.cpp closing_rest.cpp text_file.cpp output_file.cpp toml_names.cpp
  DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS fmt::fmt PkgConfig::TOMLPLUSPLUS)
