# What both backends share: the trial's types, the object catalogue, the controller's named
# parameters and the trial's checks and plan. Knows nothing of ODE or CAN.
graspctl_library(protocol
  SOURCES data_files.cpp trial_types.cpp object_catalogue.cpp trial_parameters.cpp trial_plan.cpp
    control_cycle.cpp metric_recorders.cpp trial_script.cpp disturbance.cpp
  DEPENDS graspctl::controller Eigen3::Eigen
  PRIVATE_DEPENDS fmt::fmt PkgConfig::TOMLPLUSPLUS)
target_compile_definitions(graspctl_protocol PRIVATE
  GRASPCTL_SOURCE_DATA_DIR="${GRASPCTL_DATA_DIR}")
