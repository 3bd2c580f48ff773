#include "console/param_filters.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "console/commands.hpp"
#include "controller/errors.hpp"
#include "sim/trial_parameters.hpp"

namespace graspctl {

std::vector<ParamFilter> swept_value_filters(const std::vector<std::string>& items,
                                             const TrialStore& store,
                                             const CampaignInfo& campaign) {
  std::vector<ParamFilter> out;
  if (items.empty()) return out;
  const auto swept = store.swept_values(campaign.id);
  for (const auto& [name, value] : parse_param_overrides(items)) {
    const TrialParameter& p = require_trial_parameter(name);
    const auto it =
        std::find_if(swept.begin(), swept.end(), [&](const auto& e) { return e.first == p.name; });
    if (it == swept.end()) {
      std::vector<std::string> names;
      names.reserve(swept.size());
      for (const auto& e : swept)
        names.push_back(e.first);
      throw ConfigError(fmt::format(
          "--param {}={}: campaign '{}' does not sweep {} ({})", name, value, campaign.name, p.name,
          names.empty() ? "it sweeps nothing"
                        : fmt::format("it sweeps {}", fmt::join(names, ", "))));
    }
    if (std::find(it->second.begin(), it->second.end(), value) == it->second.end())
      throw ConfigError(
          fmt::format("--param {}={}: no trial of campaign '{}' has {} = {} (its "
                      "values: {})",
                      name, value, campaign.name, p.name, value, fmt::join(it->second, ", ")));
    out.push_back({p.name, value});
  }
  return out;
}

}  // namespace graspctl
