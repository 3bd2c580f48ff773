#pragma once
// Seeded random cases for the property tests. The number of cases scales with the environment
// variable GRASPCTL_PROPERTY_SCALE (default 1): GRASPCTL_PROPERTY_SCALE=100 runs a hundred times
// as many, and a fraction fewer, never less than one: the sanitizer pass of scripts/run-tests runs
// a tenth (0.1, cmake/GraspctlSanitizers.cmake), the first cases of the same seeded sequence,
// since the Release pass runs them all.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl::testing {

inline int property_cases(int base) {
  const char* env = std::getenv("GRASPCTL_PROPERTY_SCALE");
  const double scale = env != nullptr ? std::strtod(env, nullptr) : 1.0;
  if (!(scale > 0.0)) return base;
  return std::max(1, static_cast<int>(std::lround(base * scale)));
}

// a posture of finger drawn uniformly within its joint limits
inline Eigen::Vector3d random_posture(const FingerModel& finger, std::mt19937_64& rng) {
  Eigen::Vector3d q;
  for (int j = 0; j < kDofPerFinger; ++j) {
    const JointLimits& l = finger.joints[static_cast<std::size_t>(j)];
    q(j) = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

inline FingerMatrix random_hand_posture(const HandModel& model, std::mt19937_64& rng) {
  FingerMatrix q = FingerMatrix::Zero();
  for (int f = 0; f < model.finger_count(); ++f)
    q.col(f) = random_posture(model.fingers()[static_cast<std::size_t>(f)], rng);
  return q;
}

}  // namespace graspctl::testing
