#include "console/tui/map_image.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "controller/errors.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"

namespace graspctl {
namespace {

constexpr double kMmToM = 1e-3;  // the database speaks millimetres; the renderer SI

std::string pretty_object(std::string id) {
  std::replace(id.begin(), id.end(), '_', ' ');
  return id;
}

}  // namespace

std::string engine_suffix(const GraspSetting& s) {
  return s.engine.empty() || s.engine == "ode" ? "" : " on " + s.engine;
}

std::string setting_name(const GraspSetting& s) {
  const std::string swept = params_label(s.params);
  return fmt::format("{}/{}/{}{}{}", s.object, s.form, s.approach,
                     swept.empty() ? "" : fmt::format(" ({})", swept), engine_suffix(s));
}

render::SuccessMap build_success_map(const TrialStore& store, const CampaignInfo& campaign,
                                     const GraspSetting& setting) {
  const std::vector<MapCell> cells = store.success_map(campaign.id, setting);
  render::SuccessMap map;
  const std::string swept = params_label(setting.params);
  map.title =
      fmt::format("{}, {} fingers, {}{}{}", pretty_object(setting.object), setting.form,
                  setting.approach, swept.empty() ? "" : ", " + swept, engine_suffix(setting));
  int attempts = 0;
  for (const MapCell& c : cells) {
    render::MapCell m;
    m.offset = {c.offset_x_mm * kMmToM, c.offset_y_mm * kMmToM};
    m.adaptive_successes = c.adaptive.successes;
    m.adaptive_attempts = c.adaptive.attempts();
    m.non_adaptive_successes = c.non_adaptive.successes;
    m.non_adaptive_attempts = c.non_adaptive.attempts();
    attempts += m.adaptive_attempts + m.non_adaptive_attempts;
    map.step = c.step_mm * kMmToM;
    map.cells.push_back(m);
  }
  if (attempts == 0) {
    throw ConfigError(fmt::format(
        "campaign '{}' has no finished trials for {} yet: run it first (graspctl campaign run)",
        campaign.name, setting_name(setting)));
  }
  if (!(map.step > 0)) {
    throw ConfigError(fmt::format(
        "campaign '{}' places objects at random, not on a grid: a success map needs a grid "
        "campaign",
        campaign.name));
  }
  const auto approach = parse_approach(setting.approach);
  if (!approach) {
    throw ConfigError(fmt::format("campaign '{}': unknown approach '{}' in the database",
                                  campaign.name, setting.approach));
  }
  const ObjectModel& object = ObjectCatalogue::default_catalogue().get(setting.object);
  const GraspPlan plan =
      plan_grasp(default_hand_model(), setting.form, *approach, expected_object(object));
  render::set_plan_geometry(map, plan);
  return map;
}

render::CoveredAreas write_campaign_map(const TrialStore& store, const CampaignInfo& campaign,
                                        const GraspSetting& setting,
                                        const std::filesystem::path& path, int width, int height) {
  render::SuccessMap map = build_success_map(store, campaign, setting);
  map.title = fmt::format("{}: {}", campaign.name, map.title);
  render::write_success_map(map, path, width, height);
  return render::covered_areas(map);
}

}  // namespace graspctl
