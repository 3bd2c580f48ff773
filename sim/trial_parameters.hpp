#pragma once
//! The named parameters of a simulated trial: the registry that campaign files ([controller],
//! [sweep]), `graspctl trial --param` and `graspctl parameters` share. Every parameter has a
//! qualified name (its group, a dot, its field), a unit at the user's edge (SI, as the campaign
//! file's [controller] table), a range with the reason for it, and a default:
//!   controller.NAME  every field of ControllerParams (its ranges, from ControllerParams::info());
//!   physics.NAME     the world's contact parameters (sim::PhysicsParams);
//!   trial.NAME       the trial's script and its seeded variability (TrialOptions);
//!   object.NAME      the trial's object, over the catalogue's value (friction, mass).
//! A name without a group is a controller parameter (the [controller] table and `--param` have
//! always taken those). The success criterion's thresholds (TrialOptions::min_lift_fraction,
//! max_tilt, max_lift_rotation, max_hold_slip) are not parameters of the model and not here.
//! A trial on a hand (the real one or its emulator) honours the controller's parameters only.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "controller/controller_params.hpp"
#include "sim/object_catalogue.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"

namespace graspctl {

//! What a trial parameter acts on.
enum class ParameterGroup : std::uint8_t {
  kController = 0,  //!< the grasp controller (ControllerParams)
  kPhysics = 1,     //!< the simulated world (sim::PhysicsParams)
  kTrial = 2,       //!< the trial's script and variability (TrialOptions)
  kObject = 3,      //!< the trial's object (sim::ObjectModel), over the catalogue's value
};

//! "controller", "physics", "trial" or "object": the prefix of the qualified names.
const char* to_string(ParameterGroup group) noexcept;

//! One named parameter of a trial.
struct TrialParameter {
  std::string name;  //!< qualified: "controller.closing_speed", "physics.table_friction"
  ParameterGroup group = ParameterGroup::kController;
  std::string_view unit;     //!< SI; "-" for a ratio, "cycles" for a count
  std::string_view meaning;  //!< one line
  ParameterRange range;      //!< the values it may take
  bool whole = false;        //!< a count or a mode: whole numbers only
  //! its value when nothing overrides it; empty for the object's parameters, whose default is
  //! the catalogue's value for the trial's object
  std::optional<double> default_value;
  std::string_view source;  //!< why the range is what it is
  //! where it acts: the field's name in ControllerParams, or the member it sets
  std::string_view controller_name;
  double sim::PhysicsParams::*physics = nullptr;
  double TrialOptions::*option = nullptr;
  double sim::ObjectModel::*object = nullptr;

  //! Whether a trial on a hand (real or emulated) can honour it: only the controller's.
  bool on_hand() const noexcept { return group == ParameterGroup::kController; }
};

//! Every trial parameter: the controller's in ControllerParams' order, then physics, trial and
//! object.
const std::vector<TrialParameter>& trial_parameters();

//! The parameter called name (qualified, or a controller parameter's bare name); null if none.
const TrialParameter* find_trial_parameter(std::string_view name) noexcept;

//! The parameter called name; throws ConfigError naming it for an unknown name (listing what its
//! group has) or a success criterion's threshold.
const TrialParameter& require_trial_parameter(std::string_view name);

//! The parameter called name, checked to take value. Throws ConfigError naming the parameter for
//! an unknown name (listing what its group has), a success criterion, a non-finite value, a
//! fraction for a whole number, or a value outside the range (naming the value and the range).
const TrialParameter& check_trial_parameter(std::string_view name, double value);

//! Overrides by name, in SI units, applied in order (a later one of the same name wins).
using ParameterValues = std::vector<std::pair<std::string, double>>;

//! The copies a trial's overrides change; a null target's overrides are checked, not applied.
struct ParameterTargets {
  ControllerParams* controller = nullptr;
  sim::PhysicsParams* physics = nullptr;
  TrialOptions* options = nullptr;
  sim::ObjectModel* object = nullptr;
};

//! Checks every override (check_trial_parameter) and applies each to its target. Throws
//! ConfigError for the first bad one; the controller's are not validated together here
//! (ControllerParams::validate does that).
void apply_trial_parameters(const ParameterValues& values, const ParameterTargets& targets);

//! The names of the overrides that only a simulated world can honour (every group but the
//! controller), in order, once each.
std::vector<std::string> world_parameters(const ParameterValues& values);

//! "[0.05, 1.5]", or with the unit "(0, 0.2) m" (no unit for "-").
std::string range_text(const TrialParameter& parameter);

}  // namespace graspctl
