#include "controller/controller_params.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "controller/contact_detector.hpp"
#include "controller/errors.hpp"

namespace graspctl {
namespace {

// how a parameter is stored
enum class Kind { kReal, kCount, kMode };

struct Field {
  ControllerParamInfo info;
  Kind kind = Kind::kReal;
  double ControllerParams::*real = nullptr;
  int ControllerParams::*count = nullptr;
};

constexpr ParameterRange closed(double min, double max) {
  return {min, max, false, false};
}
// above 0, at most max
constexpr ParameterRange above_zero(double max) {
  return {0.0, max, true, false};
}

constexpr Field real(std::string_view name, double ControllerParams::*member, std::string_view unit,
                     std::string_view meaning, ParameterRange range, std::string_view source) {
  return {{name, unit, meaning, range, false, source}, Kind::kReal, member, nullptr};
}
constexpr Field count(std::string_view name, int ControllerParams::*member,
                      std::string_view meaning, ParameterRange range, std::string_view source) {
  return {{name, "cycles", meaning, range, true, source}, Kind::kCount, nullptr, member};
}

// the ranges: where the physics or the control law bounds a value, that bound; elsewhere a
// choice (most often up to ten times the default), said as such
constexpr std::array kFields = {
    real("grasp_stiffness", &ControllerParams::grasp_stiffness, "N/m",
         "stiffness of the grasp springs, thumb to every finger (eq. 2)", above_zero(2200.0),
         "positive; chosen bound: ten times the paper's 220 N/m (at 2200 N/m the 0.02 m of "
         "preload and squeeze ask 44 N, far beyond the about 10 N a fingertip's joint torque "
         "limits give)"),
    real("grasp_damping", &ControllerParams::grasp_damping, "Ns/m",
         "damping along a grasp spring when damping_mode = 1", closed(0.0, 1000.0),
         "chosen bound: ten times the paper's 100 Ns/m (the controller applies at most m_u / "
         "cycle, about 5-10 Ns/m at 1 kHz on this hand)"),
    real("grasp_damping_ratio", &ControllerParams::grasp_damping_ratio, "-",
         "xi of double diagonalization for the grasp springs (eq. 9)", closed(0.0, 5.0),
         "0: undamped; chosen bound: 5, heavily overdamped (1 is critical)"),
    real("collision_stiffness", &ControllerParams::collision_stiffness, "N/m",
         "stiffness of the collision springs between adjacent fingers (eq. 15)",
         closed(0.0, 1600.0),
         "0: no collision springs; chosen bound: ten times the paper's 160 N/m"),
    real("collision_damping", &ControllerParams::collision_damping, "Ns/m",
         "damping along a collision spring when damping_mode = 1", closed(0.0, 800.0),
         "chosen bound: ten times the paper's 80 Ns/m"),
    real("collision_damping_ratio", &ControllerParams::collision_damping_ratio, "-",
         "xi of double diagonalization for the collision springs", closed(0.0, 5.0),
         "0: undamped; chosen bound: 5, heavily overdamped (1 is critical)"),
    real("safe_distance", &ControllerParams::safe_distance, "m",
         "l_safe: collision springs repel only below it (eq. 15)", {0.0, 0.2, true, true},
         "positive; chosen bound: below 0.2 m (the open hand spans 0.12 m: beyond that every "
         "collision spring repels at every posture)"),
    Field{
        {"damping_mode", "-", "0: double diagonalization with the damping ratios, 1: given in Ns/m",
         closed(0.0, 1.0), true, "one of the two modes"},
        Kind::kMode,
        nullptr,
        nullptr},
    real("cycle_period", &ControllerParams::cycle_period, "s", "control cycle", closed(1e-5, 0.02),
         "100 kHz to 50 Hz around the paper's 1 kHz (the simulation also needs a whole number of "
         "0.5 ms physics steps)"),
    real("contact_threshold", &ControllerParams::contact_threshold, "Nm",
         "filtered external joint torque that counts as contact", above_zero(0.1),
         "positive; chosen bound: half the about 0.2 Nm a drawn finger's 2.2 N preload gives at "
         "a joint (docs/controller.md), so that contacts stay detectable"),
    count("contact_window", &ControllerParams::contact_window,
          "moving average of the external torque estimate", closed(1.0, kMaxContactWindow),
          "1 (no averaging) to the detector's buffer of 64 cycles (64 ms at 1 kHz)"),
    count("contact_debounce", &ControllerParams::contact_debounce,
          "consecutive filtered samples above the threshold", closed(1.0, 1000.0),
          "chosen bound: 1 to 1000 cycles (1 s at 1 kHz)"),
    real("torque_feedback_gain", &ControllerParams::torque_feedback_gain, "-",
         "K_tau of eq. (14) and (18), 1 <= K_tau < 2", {1.0, 2.0, false, true},
         "stability bound: the feedback of the one-cycle-late estimate converges only for "
         "K_tau < 2; eq. (14) needs K_tau >= 1"),
    real("impedance_stiffness", &ControllerParams::impedance_stiffness, "N/m",
         "Cartesian stiffness of a fingertip along its trajectory", above_zero(3000.0),
         "positive; chosen bound: ten times the default 300 N/m"),
    real("impedance_damping", &ControllerParams::impedance_damping, "Ns/m",
         "Cartesian damping of a fingertip", closed(0.0, 40.0),
         "chosen bound: ten times the default 4 Ns/m"),
    real("closing_speed", &ControllerParams::closing_speed, "m/s",
         "speed of the desired point along a trajectory", above_zero(1.0),
         "positive; chosen bound: 1 m/s, crossing the 0.12 m opening in about 0.1 s"),
    real("squeeze_depth", &ControllerParams::squeeze_depth, "m",
         "how far past the planned surface point a trajectory ends", closed(0.0, 0.05),
         "geometric bound: at most 0.05 m, under half the 0.12 m opening"),
    real("joint_stiffness", &ControllerParams::joint_stiffness, "Nm/rad",
         "joint impedance holding the open posture", above_zero(20.0),
         "positive; chosen bound: ten times the default 2 Nm/rad"),
    real("joint_damping", &ControllerParams::joint_damping, "Nm s/rad",
         "joint damping of the open posture", closed(0.0, 0.1),
         "chosen bound: ten times the default 0.01 Nm s/rad"),
    real("compliant_damping", &ControllerParams::compliant_damping, "Nm s/rad",
         "joint damping of a finger in compliant contact (k_p = 0)", closed(0.0, 0.05),
         "chosen bound: ten times the default 0.005 Nm s/rad"),
    real("contact_preload", &ControllerParams::contact_preload, "m",
         "grasp rest lengths below the planned distances while fingers are drawn",
         closed(0.0, 0.05), "geometric bound: at most 0.05 m, under half the 0.12 m opening"),
    real("drawing_speed", &ControllerParams::drawing_speed, "m/s",
         "rest lengths shrink at this speed while fingers are drawn (0: at once)", closed(0.0, 1.0),
         "0: at once, as in the paper; chosen bound: 1 m/s"),
    real("guide_stiffness", &ControllerParams::guide_stiffness, "N/m",
         "keeps a spring-driven finger on its planned line, acting across it (0: off)",
         closed(0.0, 5000.0), "0: off, as in the paper; chosen bound: 5000 N/m"),
    real("draw_timeout", &ControllerParams::draw_timeout, "s",
         "a finger drawn this long without touching has missed the object", above_zero(10.0),
         "positive; chosen bound: 10 s, beyond the trial's 4 s closing timeout"),
    real("squeeze", &ControllerParams::squeeze, "m",
         "further reduction of the rest lengths once every finger is in contact", closed(0.0, 0.05),
         "geometric bound: at most 0.05 m, under half the 0.12 m opening"),
    real("squeeze_time", &ControllerParams::squeeze_time, "s", "duration of the squeeze ramp",
         closed(0.0, 10.0),
         "0: at once; chosen bound: 10 s, far beyond the trial's 0.4 s squeeze wait"),
    real("squeeze_torque_share", &ControllerParams::squeeze_torque_share, "-",
         "the squeeze ramp holds while a joint of the form is asked more than this share of its "
         "torque limit",
         closed(0.1, 10.0),
         "design choice: 0.8 keeps a fifth of each joint's limit for the lift (half the 250 g "
         "bottle's weight on the thumb at its 0.1 m reach is 0.12 Nm, 12 % of the base joint's "
         "1 Nm); 1: up to saturation; 10: the ramp never holds"),
    real("across_margin", &ControllerParams::across_margin, "m",
         "approach clearance: the error across the closing direction the descent must clear",
         closed(0.0, 0.03),
         "plan choice: 10 mm, two cells of the paper's 5 mm maps across; bound: 30 mm, half "
         "the finger row's width beside the object"),
    real("plan_clearance", &ControllerParams::plan_clearance, "m",
         "clearance of the hand from the widened footprint on the way down and from the table",
         closed(0.001, 0.02),
         "plan choice: 5 mm, a little more than the arm's placement error; chosen bounds: 1 to "
         "20 mm"),
    real("tip_gap", &ControllerParams::tip_gap, "m",
         "least gap between adjacent fingertips across their parallel lines", closed(0.0, 0.01),
         "0: the tips may touch side by side; chosen bound: 10 mm, beyond which four fingers no "
         "longer fit round the 50 mm bottle"),
    real("depth_spread", &ControllerParams::depth_spread, "m",
         "from the top, how far from a common depth each finger may touch the object",
         closed(0.0, 0.05),
         "0: every finger at one depth; chosen bound: 50 mm, about the shortest object's height"),
    real("fan_angle", &ControllerParams::fan_angle, "rad",
         "from the top, the fingers fan round the object at most this far from the closing axis",
         closed(0.0, 1.3),
         "0: every finger on the closing axis; bound: 1.3 rad (75 deg), beyond which the closing "
         "motion only grazes the surface"),
    real("least_grasp_fraction", &ControllerParams::least_grasp_fraction, "-",
         "the lowest grasp height, as a fraction of the object's height (none of its own)",
         closed(0.1, 0.95),
         "plan choice: half the height, at or above an upright object's centre of mass; bounds: "
         "0.1 to 0.95 of the height"),
};

const Field* find(std::string_view name) noexcept {
  for (const Field& f : kFields)
    if (f.info.name == name) return &f;
  return nullptr;
}

[[noreturn]] void unknown(std::string_view name) {
  std::string list;
  for (const Field& f : kFields)
    list += fmt::format("{}{}", list.empty() ? "" : ", ", f.info.name);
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
    out.push_back(f.info.name);
  return out;
}

std::string ControllerParams::describe() {
  const ControllerParams defaults;
  std::string out;
  for (const Field& f : kFields)
    out += fmt::format("{:<24} {:>9g} {:<9} {}\n", f.info.name, defaults.get(f.info.name),
                       f.info.unit, f.info.meaning);
  return out;
}

const std::vector<ControllerParamInfo>& ControllerParams::info() {
  static const std::vector<ControllerParamInfo> kAll = [] {
    std::vector<ControllerParamInfo> out;
    out.reserve(kFields.size());
    for (const Field& f : kFields)
      out.push_back(f.info);
    return out;
  }();
  return kAll;
}

bool ParameterRange::contains(double value) const noexcept {
  const bool above = min_open ? value > min : value >= min;
  const bool below = max_open ? value < max : value <= max;
  return above && below;
}

std::string ParameterRange::text() const {
  return fmt::format("{}{}, {}{}", min_open ? "(" : "[", min, max, max_open ? ")" : "]");
}

void ControllerParams::validate() const {
  // every value within the range its field declares (a NaN is in none)
  for (const Field& f : kFields) {
    const double v = get(f.info.name);
    if (!f.info.range.contains(v))
      throw ConfigError(fmt::format("controller parameter {}: expected a value in {}{}, found {}",
                                    f.info.name, f.info.range.text(),
                                    f.info.unit == "-" ? "" : " " + std::string(f.info.unit), v));
  }
}

}  // namespace graspctl
