#pragma once
//! The disturbance test after a trial's hold (docs/quality.md): how hard the grasp can be pulled
//! before the object moves in the hand, or whether it recovers from a bump. The trial's outcome
//! stays the lift's; the test's results are metrics of their own (TrialMetrics).

#include <array>
#include <optional>
#include <string_view>

#include <Eigen/Core>

namespace graspctl {

struct TrialMetrics;

enum class DisturbanceKind {
  kNone,
  //! a force ramp on the object's centre of mass along +x, -x, +y, -y, +z, -z in turn, each from
  //! the held state: the largest force held before the object moves relative to the palm
  kPull6,
  //! a short push on the object's side, then a wait: whether the grasp recovers
  kBump,
};

std::string_view to_string(DisturbanceKind kind) noexcept;
//! "none", "pull6" or "bump"; nullopt for anything else
std::optional<DisturbanceKind> parse_disturbance_kind(std::string_view text) noexcept;

//! The six pull directions, in this order, in the world (object) frame: x is the closing
//! direction, z up.
inline constexpr std::array<std::string_view, 6> kPullDirections = {"+x", "-x", "+y",
                                                                    "-y", "+z", "-z"};
Eigen::Vector3d pull_direction(int k) noexcept;

struct DisturbanceParams {
  DisturbanceKind kind = DisturbanceKind::kNone;
  //! pull6: the force the ramp ends at; bump: the push's force; in multiples of the object's
  //! weight [-]; 0: the kind's default
  double magnitude = 0.0;
  //! pull6: the ramp's duration per direction; bump: the push's [s]; 0: the kind's default
  double duration = 0.0;
  //! pull6: the object has moved once it is this far from its held pose relative to the palm
  //! [m]
  double move_threshold = 0.005;
  //! bump: how long the grasp is given to recover after the push [s]
  double recover_time = 0.5;

  static constexpr double kPullPeak = 10.0;  //!< pull6's default magnitude [weights]
  static constexpr double kPullRamp = 1.0;   //!< pull6's default duration [s]
  static constexpr double kBumpForce = 3.0;  //!< bump's default magnitude [weights]
  static constexpr double kBumpPush = 0.02;  //!< bump's default duration [s]
  //! the magnitude in force: the given one, else the kind's default [weights]
  double weights() const noexcept;
  //! the duration in force: the given one, else the kind's default [s]
  double ramp_or_push() const noexcept;
  //! throws ConfigError naming the field for a value outside its range (docs/quality.md)
  void validate() const;
};

//! Whether a trial's grasp passed the disturbance test it ran: pull6, when the object moved in
//! none of the six pulls; bump, when the grasp recovered. nullopt when the kind is none or the
//! test has no result (the trial failed, or a stop cut the test short).
std::optional<bool> disturbance_passed(DisturbanceKind kind, const TrialMetrics& m) noexcept;

}  // namespace graspctl
