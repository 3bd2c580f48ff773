# The ODE simulation of the hand, the table and the objects; implements HandBackend.
graspctl_library(sim
  DEPENDS graspctl::controller PkgConfig::ODE)
