#pragma once
// What the scene tests of every engine share: the palm's pose from above, a posture of every
// finger, a joint-space PD that drives the fingers, an object's tilt and a hand's set-up.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "controller/hand_model.hpp"
#include "sim/scene.hpp"

namespace graspctl::sim::test {

// palm facing down at height z above the table origin (the top approach)
inline Eigen::Isometry3d palm_down(double z, double x = 0.0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(x, 0, z);
  return t;
}

// every finger of the shipped hand at the same joint positions [rad]
inline FingerMatrix posture(double abduction, double base, double medial) {
  FingerMatrix q = FingerMatrix::Zero();
  for (int f = 0; f < default_hand_model().finger_count(); ++f)
    q.col(f) << abduction, base, medial;
  return q;
}

// joint-space PD towards q_d [Nm]
inline FingerMatrix pd(const FingerMatrix& q, const FingerMatrix& dq, const FingerMatrix& q_d,
                       double kp = 2.0, double kd = 0.02) {
  return kp * (q_d - q) - kd * dq;
}

// the angle between a pose's z axis and the world's [rad]
inline double tilt_of(const Eigen::Isometry3d& t) {
  return std::acos(std::clamp(t.linear()(2, 2), -1.0, 1.0));
}

// the shipped hand with its palm at world_T_palm and its fingers at q, without an object
inline SceneSetup hand_at(const Eigen::Isometry3d& world_T_palm, const FingerMatrix& q) {
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = world_T_palm;
  setup.q_initial = q;
  return setup;
}

}  // namespace graspctl::sim::test
