#include "sim/trial_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "controller/contact_detector.hpp"
#include "controller/errors.hpp"
#include "sim/sim_backend.hpp"

namespace graspctl {
namespace {

constexpr ParameterRange closed(double min, double max) {
  return {min, max, false, false};
}

// a parameter of the world, the script or the object, and the member it sets
struct WorldParameter {
  TrialParameter info;
  double sim::PhysicsParams::*physics = nullptr;
  double TrialOptions::*option = nullptr;
  double ObjectModel::*object = nullptr;
};

WorldParameter physics(std::string_view field, double sim::PhysicsParams::*member,
                       std::string_view unit, std::string_view meaning, ParameterRange range,
                       std::string_view source) {
  WorldParameter p{
      described_parameter(ParameterGroup::kPhysics, field, unit, meaning, range, source)};
  p.info.default_value = sim::PhysicsParams{}.*member;
  p.physics = member;
  return p;
}

WorldParameter option(std::string_view field, double TrialOptions::*member, std::string_view unit,
                      std::string_view meaning, ParameterRange range, std::string_view source) {
  WorldParameter p{
      described_parameter(ParameterGroup::kTrial, field, unit, meaning, range, source)};
  p.info.default_value = TrialOptions{}.*member;
  p.option = member;
  return p;
}

WorldParameter object(std::string_view field, double ObjectModel::*member, std::string_view unit,
                      std::string_view meaning, ParameterRange range, std::string_view source) {
  WorldParameter p{
      described_parameter(ParameterGroup::kObject, field, unit, meaning, range, source)};
  p.object = member;
  return p;
}

std::vector<WorldParameter> build_world() {
  std::vector<WorldParameter> out;
  using sim::PhysicsParams;
  out.push_back(
      physics("step", &PhysicsParams::step, "s",
              "the physics step; a control cycle is a whole number of them", closed(1e-4, 0.002),
              "numerical choice: 0.5 ms by default; 2 ms is the largest step the scene accepts "
              "(docs/simulation.md, Speed, measures what a longer step changes)"));
  out.push_back(physics(
      "table_friction", &PhysicsParams::table_friction, "-",
      "Coulomb coefficient of the table's surface (spread by the seed)", closed(0.05, 1.5),
      "typical dry friction coefficients: about 0.05-0.1 (PTFE) to about 1 and more (rubber); "
      "the catalogue's surfaces are 0.5-1.1"));
  out.push_back(
      physics("finger_contact_stiffness", &PhysicsParams::finger_contact_stiffness, "N/m",
              "stiffness of the fingertip skin's contacts", closed(3e3, 2e5),
              "modelling range: at 3e3 N/m a 5 N grasp force sinks the skin 1.7 mm; 2e5 N/m is the "
              "simulation's rigid contact (object on table)"));
  out.push_back(physics(
      "finger_contact_damping", &PhysicsParams::finger_contact_damping, "Ns/m",
      "damping of the fingertip skin's contacts", closed(3.0, 300.0),
      "modelling range: a tenth of the default 30 Ns/m up to the rigid contact's 300 Ns/m"));
  out.push_back(physics(
      "finger_patch_radius", &PhysicsParams::finger_patch_radius, "m",
      "radius of the skin's contact patch: spinning friction up to (2/3) mu a N",
      closed(0.0, 0.009),
      "0: a point contact; physical bound: the patch is no wider than the fingertip (radius "
      "9 mm on the shipped hand)"));
  out.push_back(physics(
      "finger_rolling_resistance", &PhysicsParams::finger_rolling_resistance, "m",
      "rolling resistance of the skin, as a lever arm of the normal force", closed(0.0, 0.009),
      "0: none; physical bound: the centre of pressure stays within the patch, so the lever is "
      "at most the patch radius, at most the fingertip's 9 mm"));
  out.push_back(option(
      "squeeze_wait", &TrialOptions::squeeze_wait, "s",
      "from the grasp being declared to the start of the lift", closed(0.0, 5.0),
      "script choice: 0 lifts at once; 5 s is far beyond the controller's 0.3 s squeeze ramp"));
  out.push_back(
      option("lift_time", &TrialOptions::lift_time, "s", "duration of the 0.1 m minimum-jerk lift",
             closed(0.25, 5.0),
             "physical bound: at 0.25 s the lift's peak acceleration (5.77 h / T^2) is 9.2 m/s^2, "
             "about 1 g; chosen bound: 5 s, a slow arm"));
  out.push_back(
      option("hold_time", &TrialOptions::hold_time, "s", "the arm holds still after the lift",
             closed(0.2, 10.0),
             "at least 0.2 s: the grasp forces are averaged over the hold's last 0.1 s; chosen "
             "bound: 10 s"));
  out.push_back(
      option("torque_noise", &TrialOptions::torque_noise, "Nm",
             "standard deviation of the joint torque sensors' noise", closed(0.0, 0.05),
             "0: ideal sensors; the default 0.005 Nm reads the paper's 'less than 0.01 Nm' as two "
             "sigma; chosen bound: ten times the default"));
  out.push_back(option("placement_jitter", &TrialOptions::placement_jitter, "m",
                       "standard deviation per axis of where the object really stands",
                       closed(0.0, 0.005),
                       "0: placed exactly; chosen bound: 5 mm, one cell of the paper's maps"));
  out.push_back(option(
      "friction_spread", &TrialOptions::friction_spread, "-",
      "relative standard deviation of the object's and the table's friction", closed(0.0, 0.3),
      "0: no spread; physical bound: the factors are clipped at 3 sigma, so at 0.3 every "
      "friction keeps at least a tenth of its value"));
  out.push_back(
      option("closing_timeout", &TrialOptions::closing_timeout, "s",
             "the arm lifts anyway once the fingers have closed this long", closed(0.5, 20.0),
             "script choice: at the default closing speed the fingers close in about 1 s"));
  out.push_back(option(
      "settle_time", &TrialOptions::settle_time, "s",
      "the fingers settle in their open posture before the arm moves", closed(0.05, 2.0),
      "script choice: the open posture's joint impedance settles in about 0.1 s; chosen bound: "
      "2 s"));
  out.push_back(option(
      "approach_distance", &TrialOptions::approach_distance, "m",
      "the arm starts this far back from the pre-grasp pose (above it from the top)",
      closed(0.02, 0.3),
      "script choice: far enough that the open hand starts clear of the object; chosen bounds: "
      "20 mm to 0.3 m"));
  out.push_back(option("approach_time", &TrialOptions::approach_time, "s",
                       "duration of the minimum-jerk approach to the pre-grasp pose",
                       closed(0.25, 5.0),
                       "script choice: 80 mm in 1 s peaks at 0.15 m/s; chosen bounds: 0.25 s (a "
                       "fast arm) to 5 s"));
  out.push_back(option(
      "rest_speed", &TrialOptions::rest_speed, "rad/s",
      "the closing has come to rest when every joint of the form is slower than this",
      closed(0.001, 0.5),
      "script choice: a closing finger moves at about 1 rad/s, one held still by its noise at "
      "about 0.005 rad/s; chosen bounds: 0.001 to 0.5 rad/s"));
  out.push_back(
      option("rest_duration", &TrialOptions::rest_duration, "s",
             "and has been for this long, every finger having made its contact or given up (0: the "
             "arm waits for the grasp or the closing timeout)",
             closed(0.0, 3.0),
             "script choice: 0.3 s, three times the squeeze ramp's settling; chosen bound: 3 s"));
  out.push_back(option("rest_earliest", &TrialOptions::rest_earliest, "s",
                       "a closing is not at rest before this long after it began", closed(0.0, 3.0),
                       "script choice: 0.3 s, before which the fingers are still accelerating; "
                       "chosen bound: 3 s"));
  out.push_back(option("lift_height", &TrialOptions::lift_height, "m",
                       "how far the arm lifts the grasp", closed(0.02, 0.3),
                       "script choice: 0.1 m clears the table by the object's own height for "
                       "most of the catalogue; chosen bounds: 20 mm to 0.3 m"));
  out.push_back(object(
      "friction", &ObjectModel::friction, "-",
      "Coulomb coefficient of the object's surface instead of the catalogue's (spread by the "
      "seed)",
      closed(0.05, 1.5),
      "typical dry friction coefficients: about 0.05-0.1 (PTFE) to about 1 and more (rubber); "
      "the catalogue's surfaces are 0.5-1.1"));
  out.push_back(object(
      "mass", &ObjectModel::mass, "kg",
      "total mass of the object instead of the catalogue's, spread over its parts by volume",
      closed(0.005, 2.0),
      "the catalogue's objects weigh 12-300 g; chosen bound: 2 kg, far more than grasp forces "
      "of a few N can hold"));
  return out;
}

const std::vector<WorldParameter>& world() {
  static const std::vector<WorldParameter> kAll = build_world();
  return kAll;
}

std::vector<TrialParameter> build() {
  std::vector<TrialParameter> out = controller_parameters();
  for (const WorldParameter& w : world())
    out.push_back(w.info);
  return out;
}

const WorldParameter& world_parameter(const TrialParameter& p) {
  for (const WorldParameter& w : world())
    if (w.info.name == p.name) return w;
  throw Error(fmt::format("parameter {}: not a parameter of the world", p.name));
}

}  // namespace

const std::vector<TrialParameter>& trial_parameters() {
  static const std::vector<TrialParameter> kAll = build();
  return kAll;
}

const TrialParameter* find_trial_parameter(std::string_view name) noexcept {
  const bool bare = name.find('.') == std::string_view::npos;
  for (const TrialParameter& p : trial_parameters()) {
    if (bare ? p.controller_name == name && !p.controller_name.empty() : p.name == name) return &p;
  }
  return nullptr;
}

const TrialParameter& require_trial_parameter(std::string_view name) {
  const TrialParameter* p = find_trial_parameter(name);
  if (p == nullptr) refuse_unknown_parameter(name, trial_parameters());
  return *p;
}

const TrialParameter& check_trial_parameter(std::string_view name, double value) {
  const TrialParameter& p = require_trial_parameter(name);
  check_parameter_value(p, value);
  return p;
}

void apply_trial_parameters(const ParameterValues& values, const ParameterTargets& targets) {
  for (const auto& [name, value] : values) {
    const TrialParameter& p = check_trial_parameter(name, value);
    if (p.group == ParameterGroup::kController) {
      if (targets.controller != nullptr) targets.controller->set(p.controller_name, value);
      continue;
    }
    const WorldParameter& w = world_parameter(p);
    if (w.physics != nullptr && targets.physics != nullptr) targets.physics->*(w.physics) = value;
    if (w.option != nullptr && targets.options != nullptr) targets.options->*(w.option) = value;
    if (w.object != nullptr && targets.object != nullptr) targets.object->*(w.object) = value;
  }
}

void check_simulated_setting(const ParameterValues& values) {
  ControllerParams controller;
  sim::PhysicsParams physics;
  TrialOptions options;
  apply_trial_parameters(values, {&controller, &physics, &options});
  controller.validate();
  sim::physics_steps_per_cycle(controller.cycle_period, physics.step);
}

void apply_controller_overrides(const ParameterValues& values, ControllerParams& params) {
  apply_trial_parameters(values, {&params});
}

}  // namespace graspctl
