#pragma once
//! Where a campaign's trials run: the one dispatch point from a campaign's backend field ("sim",
//! or "can:IFACE" for a real hand on a CAN interface) to the trial function the runner calls.

#include <string_view>

#include "trials/campaign.hpp"
#include "trials/runner.hpp"

namespace graspctl {

//! Checks a campaign against what its backend can do, before anything is stored: the objects
//! exist in the catalogue, the hand has the forms, every offset is within the hand's reach and the
//! controller overrides are known parameters with valid values. Throws ConfigError naming the
//! problem.
void check_campaign(const Campaign& campaign);

//! The trial function of a backend. "sim" runs each trial in its own ODE world (sim/trial.hpp);
//! throws ConfigError for a backend this build cannot run.
TrialFunction trial_function(std::string_view backend);

}  // namespace graspctl
