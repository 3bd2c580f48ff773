# The ODE simulation of the hand, the table and the objects; implements HandBackend.
graspctl_library(sim
  SOURCES ode_support.cpp scene.cpp sim_backend.cpp trial.cpp trial_outcome.cpp trial_trace.cpp
    trial_parameters.cpp experiments.cpp held_hand.cpp disturbance.cpp
  DEPENDS graspctl::controller graspctl::protocol graspctl::quality PkgConfig::ODE Eigen3::Eigen
  PRIVATE_DEPENDS fmt::fmt)
