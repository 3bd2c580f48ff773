#pragma once
//! One grasp trial in the simulation: its inputs, its outcome and its metrics. The outcome comes
//! from the physics of the trial (where the object ended up relative to the hand), never from a
//! geometric shortcut.

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "controller/grasp_types.hpp"
#include "controller/hand_model.hpp"

namespace graspctl {

//! The inputs of one trial.
struct TrialSpec {
  std::string object = "glue_stick";         //!< object catalogue id
  int form = 2;                              //!< finger form: 2, 3 or 5
  Approach approach = Approach::kTop;
  Strategy strategy = Strategy::kAdaptive;
  double offset_x = 0.0;                     //!< object's actual offset from its expected position
  double offset_y = 0.0;                     //!<   along the table's x and y axes [m]
  std::uint64_t seed = 1;                    //!< seeds placement jitter, friction spread, noise
  //! controller parameter overrides, by name (see ControllerParams), in SI units
  std::vector<std::pair<std::string, double>> params;
};

enum class Outcome : std::uint8_t { kSuccess = 0, kFailure = 1, kError = 2 };

//! "success", "failure" or "error".
const char* to_string(Outcome outcome) noexcept;

inline constexpr double kNotSeen = std::numeric_limits<double>::quiet_NaN();

//! What a trial measured. Times are from the start of the finger closing [s]; distances [m];
//! angles [rad]; forces [N]. Per-finger arrays are indexed by the hand model's finger index;
//! entries of fingers not in the form are NaN.
struct TrialMetrics {
  double approach_displacement = 0.0;  //!< object's horizontal travel while the fingers closed
  double approach_tilt = 0.0;          //!< object's largest tilt while the fingers closed
  int first_contact_finger = -1;       //!< finger that touched first (-1: none did)
  double first_contact_time = kNotSeen;
  std::array<double, kMaxFingers> contact_time{kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen};
  std::array<double, kMaxFingers> grasp_force{kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen};
  double lift_height = 0.0;            //!< object's height gained by the end of the hold
  double hold_slip = 0.0;              //!< object's motion relative to the palm during the hold
  double final_tilt = 0.0;             //!< object's tilt at the end of the trial
  double simulated_time = 0.0;         //!< [s]
  int solver_messages = 0;             //!< ODE messages (LCP warnings) during the trial
};

//! The result of one trial.
struct TrialResult {
  TrialSpec spec;
  Outcome outcome = Outcome::kError;
  //! why it failed or erred: "tipped", "slid_out", "missed", "dropped", "not_lifted",
  //! "blow_up", ...; empty on success
  std::string failure_reason;
  TrialMetrics metrics;
};

}  // namespace graspctl
