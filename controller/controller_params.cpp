#include "controller/controller_params.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

// how a parameter is stored and what it means
enum class Kind { kReal, kCount, kMode };

struct Field {
  std::string_view name;
  Kind kind;
  double ControllerParams::*real;
  int ControllerParams::*count;
  std::string_view unit;
  std::string_view meaning;
};

constexpr Field real(std::string_view name, double ControllerParams::*member, std::string_view unit,
                     std::string_view meaning) {
  return {name, Kind::kReal, member, nullptr, unit, meaning};
}
constexpr Field count(std::string_view name, int ControllerParams::*member,
                      std::string_view meaning) {
  return {name, Kind::kCount, nullptr, member, "cycles", meaning};
}

constexpr std::array kFields = {
    real("grasp_stiffness", &ControllerParams::grasp_stiffness, "N/m",
         "stiffness of the grasp springs, thumb to every finger (eq. 2)"),
    real("grasp_damping", &ControllerParams::grasp_damping, "Ns/m",
         "damping along a grasp spring when damping_mode = 1"),
    real("grasp_damping_ratio", &ControllerParams::grasp_damping_ratio, "-",
         "xi of double diagonalization for the grasp springs (eq. 9)"),
    real("collision_stiffness", &ControllerParams::collision_stiffness, "N/m",
         "stiffness of the collision springs between adjacent fingers (eq. 15)"),
    real("collision_damping", &ControllerParams::collision_damping, "Ns/m",
         "damping along a collision spring when damping_mode = 1"),
    real("collision_damping_ratio", &ControllerParams::collision_damping_ratio, "-",
         "xi of double diagonalization for the collision springs"),
    real("safe_distance", &ControllerParams::safe_distance, "m",
         "l_safe: collision springs repel only below it (eq. 15)"),
    Field{"damping_mode", Kind::kMode, nullptr, nullptr, "-",
          "0: double diagonalization with the damping ratios, 1: given in Ns/m"},
    real("cycle_period", &ControllerParams::cycle_period, "s", "control cycle"),
    real("contact_threshold", &ControllerParams::contact_threshold, "Nm",
         "filtered external joint torque that counts as contact"),
    count("contact_window", &ControllerParams::contact_window,
          "moving average of the external torque estimate"),
    count("contact_debounce", &ControllerParams::contact_debounce,
          "consecutive filtered samples above the threshold"),
    real("torque_feedback_gain", &ControllerParams::torque_feedback_gain, "-",
         "K_tau of eq. (14) and (18), 1 <= K_tau < 2"),
    real("impedance_stiffness", &ControllerParams::impedance_stiffness, "N/m",
         "Cartesian stiffness of a fingertip along its trajectory"),
    real("impedance_damping", &ControllerParams::impedance_damping, "Ns/m",
         "Cartesian damping of a fingertip"),
    real("closing_speed", &ControllerParams::closing_speed, "m/s",
         "speed of the desired point along a trajectory"),
    real("squeeze_depth", &ControllerParams::squeeze_depth, "m",
         "how far past the planned surface point a trajectory ends"),
    real("joint_stiffness", &ControllerParams::joint_stiffness, "Nm/rad",
         "joint impedance holding the open posture"),
    real("joint_damping", &ControllerParams::joint_damping, "Nm s/rad",
         "joint damping of the open posture"),
    real("compliant_damping", &ControllerParams::compliant_damping, "Nm s/rad",
         "joint damping of a finger in compliant contact (k_p = 0)"),
    real("contact_preload", &ControllerParams::contact_preload, "m",
         "grasp rest lengths below the planned distances while fingers are drawn"),
    real("drawing_speed", &ControllerParams::drawing_speed, "m/s",
         "rest lengths shrink at this speed while fingers are drawn (0: at once)"),
    real("guide_stiffness", &ControllerParams::guide_stiffness, "N/m",
         "keeps a spring-driven finger on its planned line, acting across it (0: off)"),
    real("draw_timeout", &ControllerParams::draw_timeout, "s",
         "a finger drawn this long without touching has missed the object"),
    real("squeeze", &ControllerParams::squeeze, "m",
         "further reduction of the rest lengths once every finger is in contact"),
    real("squeeze_time", &ControllerParams::squeeze_time, "s", "duration of the squeeze ramp"),
};

const Field* find(std::string_view name) noexcept {
  for (const Field& f : kFields)
    if (f.name == name) return &f;
  return nullptr;
}

[[noreturn]] void unknown(std::string_view name) {
  std::string list;
  for (const Field& f : kFields)
    list += fmt::format("{}{}", list.empty() ? "" : ", ", f.name);
  throw ConfigError(
      fmt::format("controller parameter '{}': unknown (valid names: {})", name, list));
}

}  // namespace

void ControllerParams::set(std::string_view name, double value) {
  const Field* f = find(name);
  if (f == nullptr) unknown(name);
  if (!std::isfinite(value))
    throw ConfigError(
        fmt::format("controller parameter {}: expected a finite number, found {}", name, value));
  switch (f->kind) {
    case Kind::kReal:
      this->*(f->real) = value;
      break;
    case Kind::kCount:
      if (value != std::floor(value) || std::abs(value) > 1e6)
        throw ConfigError(fmt::format(
            "controller parameter {}: expected a whole number of cycles, found {}", name, value));
      this->*(f->count) = static_cast<int>(value);
      break;
    case Kind::kMode:
      if (value != 0.0 && value != 1.0)
        throw ConfigError(
            fmt::format("controller parameter damping_mode: expected 0 (double "
                        "diagonalization) or 1 (given in Ns/m), found {}",
                        value));
      damping_mode = value == 0.0 ? DampingMode::kDoubleDiagonalization : DampingMode::kGiven;
      break;
  }
}

double ControllerParams::get(std::string_view name) const {
  const Field* f = find(name);
  if (f == nullptr) unknown(name);
  switch (f->kind) {
    case Kind::kReal:
      return this->*(f->real);
    case Kind::kCount:
      return this->*(f->count);
    case Kind::kMode:
      return damping_mode == DampingMode::kDoubleDiagonalization ? 0.0 : 1.0;
  }
  return 0.0;
}

std::vector<std::string_view> ControllerParams::names() {
  std::vector<std::string_view> out;
  out.reserve(kFields.size());
  for (const Field& f : kFields)
    out.push_back(f.name);
  return out;
}

std::string ControllerParams::describe() {
  const ControllerParams defaults;
  std::string out;
  for (const Field& f : kFields)
    out += fmt::format("{:<24} {:>9g} {:<9} {}\n", f.name, defaults.get(f.name), f.unit, f.meaning);
  return out;
}

void ControllerParams::validate() const {
  auto fail = [](std::string_view name, std::string_view expected, double found) {
    throw ConfigError(
        fmt::format("controller parameter {}: expected {}, found {}", name, expected, found));
  };
  // every real must be finite first: a NaN would pass the range checks below
  for (const Field& f : kFields)
    if (f.kind == Kind::kReal && !std::isfinite(this->*(f.real)))
      fail(f.name, "a finite number", this->*(f.real));
  auto positive = [&](std::string_view name, double v) {
    if (!(v > 0.0)) fail(name, "a positive number", v);
  };
  auto non_negative = [&](std::string_view name, double v) {
    if (!(v >= 0.0)) fail(name, "a number >= 0", v);
  };
  positive("grasp_stiffness", grasp_stiffness);
  non_negative("grasp_damping", grasp_damping);
  non_negative("grasp_damping_ratio", grasp_damping_ratio);
  non_negative("collision_stiffness", collision_stiffness);
  non_negative("collision_damping", collision_damping);
  non_negative("collision_damping_ratio", collision_damping_ratio);
  if (!(safe_distance > 0.0 && safe_distance < 0.2))
    fail("safe_distance", "a distance between 0 and 0.2 m", safe_distance);
  if (!(cycle_period >= 1e-5 && cycle_period <= 0.02))
    fail("cycle_period", "a period from 1e-5 to 0.02 s", cycle_period);
  positive("contact_threshold", contact_threshold);
  if (contact_window < 1 || contact_window > 64)
    fail("contact_window", "1 to 64 cycles", contact_window);
  if (contact_debounce < 1 || contact_debounce > 1000)
    fail("contact_debounce", "1 to 1000 cycles", contact_debounce);
  // the torque feedback acts on the estimate of the previous cycle: quasi-statically the command
  // follows tau_k = tau_c - (K_tau - 1) tau_(k-1), which only converges for K_tau < 2
  if (!(torque_feedback_gain >= 1.0 && torque_feedback_gain < 2.0))
    fail("torque_feedback_gain", "K_tau with 1 <= K_tau < 2", torque_feedback_gain);
  positive("impedance_stiffness", impedance_stiffness);
  non_negative("impedance_damping", impedance_damping);
  if (!(closing_speed > 0.0 && closing_speed <= 1.0))
    fail("closing_speed", "a speed above 0 and at most 1 m/s", closing_speed);
  if (!(squeeze_depth >= 0.0 && squeeze_depth <= 0.05))
    fail("squeeze_depth", "0 to 0.05 m", squeeze_depth);
  positive("joint_stiffness", joint_stiffness);
  non_negative("joint_damping", joint_damping);
  non_negative("compliant_damping", compliant_damping);
  if (!(contact_preload >= 0.0 && contact_preload <= 0.05))
    fail("contact_preload", "0 to 0.05 m", contact_preload);
  if (!(drawing_speed >= 0.0 && drawing_speed <= 1.0))
    fail("drawing_speed", "0 to 1 m/s", drawing_speed);
  if (!(guide_stiffness >= 0.0 && guide_stiffness <= 5000.0))
    fail("guide_stiffness", "0 to 5000 N/m", guide_stiffness);
  if (!(draw_timeout > 0.0 && draw_timeout <= 10.0))
    fail("draw_timeout", "more than 0 and at most 10 s", draw_timeout);
  if (!(squeeze >= 0.0 && squeeze <= 0.05)) fail("squeeze", "0 to 0.05 m", squeeze);
  if (!(squeeze_time >= 0.0 && squeeze_time <= 10.0))
    fail("squeeze_time", "0 to 10 s", squeeze_time);
}

}  // namespace graspctl
