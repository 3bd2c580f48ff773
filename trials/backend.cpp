#include "trials/backend.hpp"

#include <fmt/format.h>

#include <cmath>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "sim/object_catalogue.hpp"
#include "sim/trial.hpp"

namespace graspctl {

void check_campaign(const Campaign& campaign) {
  const std::string where = fmt::format("campaign '{}'", campaign.name);
  if (campaign.backend == "sim") {
    const sim::ObjectCatalogue& objects = sim::ObjectCatalogue::default_catalogue();
    for (const CampaignGrasp& g : campaign.grasps)
      if (!objects.contains(g.object)) {
        std::string ids;
        for (const auto& o : objects.objects())
          ids += (ids.empty() ? "" : ", ") + o.id;
        throw ConfigError(fmt::format("{}: no object called '{}' in the catalogue (objects: {})",
                                      where, g.object, ids));
      }
  }
  const HandModel& hand = HandModel::default_model();
  for (const CampaignGrasp& g : campaign.grasps)
    if (!hand.has_form(g.form))
      throw ConfigError(
          fmt::format("{}: the hand {} has no {}-finger form", where, hand.name(), g.form));
  // every offset within reach, in the same units the simulation checks
  const double reach_mm = max_offset(hand) * 1e3;
  double largest = 0.0;
  if (const auto* grid = std::get_if<GridPlacement>(&campaign.placement)) {
    largest = std::max({std::abs(grid->x_min_mm), std::abs(grid->x_max_mm),
                        std::abs(grid->y_min_mm), std::abs(grid->y_max_mm)});
  } else {
    largest = std::get<RandomPlacement>(campaign.placement).radius_mm;
  }
  if (largest > reach_mm + 1e-9)
    throw ConfigError(
        fmt::format("{}: offsets up to {:g} mm are beyond the hand's reach (at most "
                    "{:.0f} mm along each axis)",
                    where, largest, reach_mm));
  ControllerParams params;
  for (const auto& [name, value] : campaign.controller)
    params.set(name, value);
  try {
    params.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: [controller]: {}", where, e.what()));
  }
}

TrialFunction trial_function(std::string_view backend) {
  if (backend == "sim") {
    return [](const TrialSpec& spec) { return run_trial(spec, TrialOptions{}); };
  }
  if (backend.starts_with("can:"))
    throw ConfigError(fmt::format(
        "backend '{}': this build cannot run campaigns on a real hand yet (only 'sim')", backend));
  throw ConfigError(fmt::format("backend '{}': unknown (expected 'sim' or 'can:IFACE')", backend));
}

}  // namespace graspctl
