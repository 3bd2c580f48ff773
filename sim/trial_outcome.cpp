#include "sim/trial_outcome.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim/trial.hpp"

namespace graspctl::sim {

double world_tilt(const Eigen::Isometry3d& world_T_object) noexcept {
  return std::acos(std::clamp(world_T_object.linear()(2, 2), -1.0, 1.0));
}

double relative_tilt(const Eigen::Isometry3d& palm_T_object_ref,
                     const Eigen::Isometry3d& palm_T_object) noexcept {
  const Eigen::Vector3d a = palm_T_object_ref.linear().col(2);
  const Eigen::Vector3d b = palm_T_object.linear().col(2);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

namespace {

// the first reason a lifted object fails the criterion; empty: a success
const char* lifted_failure(const TrialMetrics& m, const TrialOptions& o) noexcept {
  // a grasp that caught the object tipped is not the planned grasp, even if the lift swings the
  // object back upright in the hand
  if (m.grasp_tilt > o.max_tilt || m.final_tilt > o.max_tilt) return "tilted";
  if (m.lift_rotation > o.max_lift_rotation) return "rotated_in_hand";
  if (m.hold_slip > o.max_hold_slip) return "slipping";
  return "";
}

// why an object that was not lifted failed
const char* unlifted_failure(const TrialMetrics& m, const FinalState& end,
                             const TrialOptions& o) noexcept {
  if (!end.touched) return "missed";
  if (end.holding >= 1 && m.lift_height > 0.2 * o.lift_height) return "slid_out";
  if (end.max_rise > 0.2 * o.lift_height) return "dropped";
  if (end.tilt > 30.0 * std::numbers::pi / 180.0) return "tipped";
  if (m.approach_displacement > end.expected_radius) return "pushed_away";
  return "not_lifted";
}

}  // namespace

const char* stability_failure(const TrialMetrics& m, const FinalState& end,
                              const TrialOptions& options) noexcept {
  const bool lifted = m.lift_height >= options.min_lift_fraction * options.lift_height &&
                      end.holding >= 2 && end.thumb_holds;
  return lifted ? lifted_failure(m, options) : unlifted_failure(m, end, options);
}

}  // namespace graspctl::sim
