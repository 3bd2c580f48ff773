#pragma once
//! The --param name=value options of the export commands: one combination of a campaign's swept
//! values, checked against what the campaign's trials have, so that a map or a table per value
//! can be written.

#include <string>
#include <vector>

#include "storage/trial_store.hpp"

namespace graspctl {

//! Parses --param name=value items (a qualified parameter name, or a controller parameter's bare
//! name) into filters by qualified name, and checks each against the campaign: a name it does
//! not sweep, or a value none of its trials has, is a ConfigError naming the option, the value
//! and the values there are.
std::vector<ParamFilter> swept_value_filters(const std::vector<std::string>& items,
                                             const TrialStore& store, const CampaignInfo& campaign);

}  // namespace graspctl
