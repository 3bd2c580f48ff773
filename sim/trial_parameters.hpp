#pragma once
//! The named parameters of a simulated trial: the registry that campaign files ([controller],
//! [sweep]), `graspctl trial --param` and `graspctl parameters` share. Every parameter has a
//! qualified name (its group, a dot, its field), a unit at the user's edge (SI, as the campaign
//! file's [controller] table), a range with the reason for it, and a default:
//!   controller.NAME  every field of ControllerParams (protocol/trial_parameters.hpp);
//!   physics.NAME     the world's contact parameters (sim::PhysicsParams);
//!   trial.NAME       the trial's script and its seeded variability (TrialOptions);
//!   object.NAME      the trial's object, over the catalogue's value (friction, mass).
//! A name without a group is a controller parameter. The success criterion's thresholds are not
//! parameters of the model and not here. A hand honours the controller's parameters only.

#include <string_view>
#include <vector>

#include "controller/controller_params.hpp"
#include "protocol/object_catalogue.hpp"
#include "protocol/trial_parameters.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"

namespace graspctl {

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

//! The copies a trial's overrides change; a null target's overrides are checked, not applied.
struct ParameterTargets {
  ControllerParams* controller = nullptr;
  sim::PhysicsParams* physics = nullptr;
  TrialOptions* options = nullptr;
  ObjectModel* object = nullptr;
};

//! Checks every override (check_trial_parameter) and applies each to its target. Throws
//! ConfigError for the first bad one; the controller's are not validated together here
//! (ControllerParams::validate does that).
void apply_trial_parameters(const ParameterValues& values, const ParameterTargets& targets);

//! Checks one whole setting of a simulated trial, before anything runs: every override
//! (check_trial_parameter), then the values together over the defaults: the controller's
//! (ControllerParams::validate) and a control cycle of a whole number of physics steps. Throws
//! ConfigError naming what is wrong.
void check_simulated_setting(const ParameterValues& values);

//! apply_trial_parameters with the controller's overrides only applied: every override checked.
void apply_controller_overrides(const ParameterValues& values, ControllerParams& params);

}  // namespace graspctl
