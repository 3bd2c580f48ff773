#pragma once
//! What every trial checks and plans before the hand moves, in simulation and on a real hand:
//! the object from the catalogue, the form, the offset within reach, the controller's parameters
//! and the grasp plan for the object where it is expected.

#include "controller/controller_params.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/hand_model.hpp"
#include "protocol/object_catalogue.hpp"
#include "protocol/trial_parameters.hpp"
#include "protocol/trial_types.hpp"

namespace graspctl {

//! A trial's checked inputs and its grasp plan.
struct TrialPlan {
  const ObjectModel* object = nullptr;  //!< the catalogue's entry of spec.object
  ControllerParams params;              //!< the defaults with spec's overrides, validated
  GraspPlan plan;                       //!< for the object where it is expected
};

//! Checks and applies a trial's overrides to the controller's parameters: the backend's registry
//! (every parameter it knows is checked; the controller's are applied).
using ApplyOverrides = void (*)(const ParameterValues& values, ControllerParams& params);

//! Checks a trial's inputs and plans its grasp. Throws ConfigError for an unknown object, a form
//! the hand does not have, an offset beyond the hand's reach or a bad controller parameter.
TrialPlan plan_trial(const TrialSpec& spec, const HandModel& hand, const ObjectCatalogue& objects,
                     ApplyOverrides apply = &apply_controller_parameters);

//! The largest offset along either table axis that the hand can reach: half the opening [m].
double max_offset(const HandModel& hand) noexcept;

}  // namespace graspctl
