#include "protocol/disturbance.hpp"

#include <fmt/format.h>

#include <cmath>

#include "controller/errors.hpp"
#include "protocol/trial_types.hpp"

namespace graspctl {

std::string_view to_string(DisturbanceKind kind) noexcept {
  switch (kind) {
    case DisturbanceKind::kNone:
      return "none";
    case DisturbanceKind::kPull6:
      return "pull6";
    case DisturbanceKind::kBump:
      return "bump";
  }
  return "none";
}

std::optional<DisturbanceKind> parse_disturbance_kind(std::string_view text) noexcept {
  for (DisturbanceKind k :
       {DisturbanceKind::kNone, DisturbanceKind::kPull6, DisturbanceKind::kBump})
    if (text == to_string(k)) return k;
  return std::nullopt;
}

Eigen::Vector3d pull_direction(int k) noexcept {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  d(k / 2) = k % 2 == 0 ? 1.0 : -1.0;
  return d;
}

double DisturbanceParams::weights() const noexcept {
  if (magnitude > 0.0) return magnitude;
  return kind == DisturbanceKind::kBump ? kBumpForce : kPullPeak;
}

double DisturbanceParams::ramp_or_push() const noexcept {
  if (duration > 0.0) return duration;
  return kind == DisturbanceKind::kBump ? kBumpPush : kPullRamp;
}

void DisturbanceParams::validate() const {
  const auto check = [](const char* name, double value, double lo, double hi, const char* unit) {
    if (!(std::isfinite(value) && value >= lo && value <= hi))
      throw ConfigError(
          fmt::format("disturbance {}: expected {} to {} {}, found {}", name, lo, hi, unit, value));
  };
  if (magnitude != 0.0)
    check("magnitude", magnitude, 0.1, 100.0, "times the object's weight (0: the kind's default)");
  check("duration", duration, 0.0, 10.0, "s (0: the kind's default)");
  // in millimetres, as the campaign file and the command line give it
  check("move_threshold_mm", move_threshold * 1e3, 0.1, 50.0, "mm");
  check("recover_time", recover_time, 0.05, 10.0, "s");
}

std::optional<bool> disturbance_passed(DisturbanceKind kind, const TrialMetrics& m) noexcept {
  switch (kind) {
    case DisturbanceKind::kNone:
      return std::nullopt;
    case DisturbanceKind::kPull6: {
      bool any_moved = false;
      for (int moved : m.pull_moved) {
        if (moved < 0) return std::nullopt;
        any_moved = any_moved || moved == 1;
      }
      return !any_moved;
    }
    case DisturbanceKind::kBump:
      if (m.bump_recovered < 0) return std::nullopt;
      return m.bump_recovered == 1;
  }
  return std::nullopt;
}

}  // namespace graspctl
