# How good a grasp is: the grasp wrench space of its contacts with linearised Coulomb cones, and
# the Ferrari-Canny epsilon and the hull volume on it. Convex hulls come from Qhull (reentrant
# API). Knows nothing of ODE or CAN.
graspctl_library(quality
  SOURCES convex_hull.cpp grasp_quality.cpp
  DEPENDS graspctl::controller Eigen3::Eigen
  PRIVATE_DEPENDS Qhull::qhull_r fmt::fmt)
