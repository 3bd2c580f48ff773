#pragma once
//! The stability criterion of a simulated trial (docs/simulation.md): its outcome and failure
//! reason from where the object ended up relative to the hand.

#include <Eigen/Geometry>

#include "protocol/trial_types.hpp"

namespace graspctl {
struct TrialOptions;
}

namespace graspctl::sim {

//! Angle of an object's axis from the world's vertical [rad].
double world_tilt(const Eigen::Isometry3d& world_T_object) noexcept;

//! Angle between the object's axis now and at the reference, both seen from the palm [rad].
double relative_tilt(const Eigen::Isometry3d& palm_T_object_ref,
                     const Eigen::Isometry3d& palm_T_object) noexcept;

//! What the outcome is judged from besides the metrics, at the end of the trial.
struct FinalState {
  bool touched = false;          //!< a finger touched the object at some time
  int holding = 0;               //!< fingers of the form touching it at the end
  bool thumb_holds = false;      //!< the thumb touches it at the end
  double max_rise = 0.0;         //!< its highest rise above where the lift began [m]
  double tilt = 0.0;             //!< its axis from the vertical at the end [rad]
  double expected_radius = 0.0;  //!< the radius of the object the hand expects [m]
};

//! The stability criterion's first failure reason that applies (options' thresholds); empty
//! when the trial succeeded.
const char* stability_failure(const TrialMetrics& m, const FinalState& end,
                              const TrialOptions& options) noexcept;

}  // namespace graspctl::sim
