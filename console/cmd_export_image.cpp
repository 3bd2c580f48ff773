// graspctl export map|panel|quality|engines: success-region maps of a campaign (Fig. 5 and Fig. 7)
// as PNG, drawn from the trial database's cells and the grasp plan's geometry (console/tui/
// map_image.*, shared with the console's map pane), a setting's grasp quality against the offset
// (console/tui/quality_image.*), and where the two physics engines disagree: one strategy's map
// with ODE and MuJoCo as its two series (trials/engine_agreement.*).
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/db_option.hpp"
#include "console/option_checks.hpp"
#include "console/param_filters.hpp"
#include "console/stop_signals.hpp"
#include "console/tui/map_image.hpp"
#include "console/tui/quality_image.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_types.hpp"
#include "render/success_map.hpp"
#include "storage/database.hpp"
#include "storage/output_guard.hpp"
#include "storage/trial_store.hpp"
#include "trials/engine_agreement.hpp"

namespace graspctl {
namespace {

constexpr double kMmToM = 1e-3;  // the database speaks millimetres; the renderer SI

// "WxH" in pixels
std::pair<int, int> parse_size(const std::string& text) {
  int w = 0;
  int h = 0;
  char x = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X')) {
    throw ConfigError(
        fmt::format("--size '{}': expected WIDTHxHEIGHT in pixels, e.g. 1024x1024", text));
  }
  return {w, h};
}

// the options the two commands share
struct MapOptions {
  std::string db;
  std::string campaign;
  std::string object;
  int form = 0;
  std::string approach;
  std::string out;
  std::string size;
  std::vector<std::string> params;  //!< --param NAME=VALUE: one combination of swept values
  std::string engine;               //!< --engine: only this physics engine's settings
  std::string strategy;             //!< --strategy (export engines)
};

// the database of a map command, opened to read, once the output is known not to be one of its
// files
Database open_for_map(const MapOptions& o) {
  const std::filesystem::path db = resolve_db_path(o.db);
  check_command_files({{CommandFile::Kind::kDatabase, "the database", db},
                       {CommandFile::Kind::kOutput, "--out", o.out, OutputFormat::kPng}});
  return Database::open(db, Database::Mode::kReadOnly);
}

// the campaign's settings that pass the filters; an unknown object, form or approach is an error
// that lists what the campaign has
std::vector<GraspSetting> select_settings(const std::vector<GraspSetting>& all, const MapOptions& o,
                                          const std::vector<ParamFilter>& params) {
  auto listed = [&](auto field) {
    std::vector<std::string> v;
    for (const GraspSetting& s : all) {
      const std::string f = field(s);
      if (std::find(v.begin(), v.end(), f) == v.end()) v.push_back(f);
    }
    return fmt::format("{}", fmt::join(v, ", "));
  };
  const auto has = [&](auto pred) { return std::any_of(all.begin(), all.end(), pred); };
  if (!o.object.empty() && !has([&](const GraspSetting& s) { return s.object == o.object; })) {
    throw ConfigError(fmt::format("--object {}: campaign '{}' has no such object (it has: {})",
                                  o.object, o.campaign,
                                  listed([](const GraspSetting& s) { return s.object; })));
  }
  if (o.form != 0 && !has([&](const GraspSetting& s) { return s.form == o.form; })) {
    throw ConfigError(
        fmt::format("--form {}: campaign '{}' has no such form (it has: {})", o.form, o.campaign,
                    listed([](const GraspSetting& s) { return std::to_string(s.form); })));
  }
  if (!o.approach.empty() &&
      !has([&](const GraspSetting& s) { return s.approach == o.approach; })) {
    throw ConfigError(fmt::format("--approach {}: campaign '{}' has no such approach (it has: {})",
                                  o.approach, o.campaign,
                                  listed([](const GraspSetting& s) { return s.approach; })));
  }
  if (!o.engine.empty() && !has([&](const GraspSetting& s) { return s.engine == o.engine; })) {
    throw ConfigError(fmt::format("--engine {}: campaign '{}' runs no trial on it (it has: {})",
                                  o.engine, o.campaign, listed([](const GraspSetting& s) {
                                    return s.engine.empty() ? std::string("none") : s.engine;
                                  })));
  }
  std::vector<GraspSetting> out;
  for (const GraspSetting& s : all) {
    if ((o.object.empty() || s.object == o.object) && (o.form == 0 || s.form == o.form) &&
        (o.approach.empty() || s.approach == o.approach) &&
        (o.engine.empty() || s.engine == o.engine) && params_match(s.params, params)) {
      out.push_back(s);
    }
  }
  if (out.empty()) {
    throw ConfigError(fmt::format("campaign '{}' has no setting with those filters (it has: {})",
                                  o.campaign, listed(setting_name)));
  }
  return out;
}

// the one setting the filters leave; more than one is an error that lists them
GraspSetting single_setting(const TrialStore& store, const CampaignInfo& campaign,
                            const MapOptions& o) {
  const auto filters = swept_value_filters(o.params, store, campaign);
  const auto settings = select_settings(store.settings(campaign.id), o, filters);
  if (settings.size() > 1) {
    std::vector<std::string> names;
    names.reserve(settings.size());
    for (const auto& s : settings)
      names.push_back(setting_name(s));
    const bool engines = std::any_of(settings.begin(), settings.end(), [&](const GraspSetting& s) {
      return s.engine != settings.front().engine;
    });
    throw ConfigError(
        fmt::format("campaign '{}' has {} settings ({}): choose one with --object, --form and "
                    "--approach{}{}",
                    o.campaign, settings.size(), fmt::join(names, ", "),
                    store.swept_values(campaign.id).empty() ? "" : ", and --param NAME=VALUE",
                    engines ? ", and --engine ode|mujoco" : ""));
  }
  return settings.front();
}

void add_map_options(CLI::App* cmd, MapOptions& o, bool filters) {
  cmd->add_option("--db", o.db, "The trial database (default: $GRASPCTL_DB, else graspctl.db)");
  cmd->add_option("--campaign", o.campaign, "The campaign (its latest revision)")
      ->required()
      ->check(not_empty("a campaign name"));
  if (filters) {
    cmd->add_option("--object", o.object, "Only this object (catalogue id)");
    cmd->add_option("--form", o.form, "Only this finger form: 2, 3 or 5");
  }
  cmd->add_option("--approach", o.approach, "Only this approach: top or side");
  cmd->add_option("--param", o.params,
                  "Only this swept value, NAME=VALUE (SI units); repeat for a sweep of several "
                  "parameters")
      ->allow_extra_args(false);
  cmd->add_option("--out", o.out, "The PNG file to write")->required();
  cmd->add_option("--size", o.size, "Picture size in pixels, WIDTHxHEIGHT");
}

void add_engine_option(CLI::App* cmd, MapOptions& o) {
  cmd->add_option("--engine", o.engine,
                  "Only this physics engine's trials: ode or mujoco (a campaign with engines = "
                  "[\"ode\", \"mujoco\"] has a setting of each)");
}

// why a campaign has no pair of trials to cross-check the engines with
std::string no_engine_pairs(const TrialStore& store, const CampaignInfo& campaign) {
  const auto settings = store.settings(campaign.id);
  const bool mujoco = std::any_of(settings.begin(), settings.end(),
                                  [](const GraspSetting& s) { return s.engine == "mujoco"; });
  if (!mujoco) {
    return fmt::format(
        "campaign '{}' runs its trials on one engine: the cross-check needs a campaign with "
        "engines = [\"ode\", \"mujoco\"] (docs/campaigns.md)",
        campaign.name);
  }
  if (const int errors = store.engine_pair_errors(campaign.id); errors > 0) {
    return fmt::format(
        "campaign '{}': each of its {} pairs of trials finished on both engines has an error on "
        "either side: nothing to compare",
        campaign.name, errors);
  }
  return fmt::format(
      "campaign '{}' has no trial finished on both engines yet: run it first (graspctl campaign "
      "run)",
      campaign.name);
}

// the strategy of an engines map: the one asked for, else the only one the setting's pairs have
std::string engines_strategy(const std::vector<EnginePair>& pairs, const GraspSetting& setting,
                             const MapOptions& o) {
  std::vector<std::string> have;
  for (const EnginePair& p : pairs)
    if (p.setting == setting && std::find(have.begin(), have.end(), p.strategy) == have.end())
      have.push_back(p.strategy);
  if (have.empty()) {
    throw ConfigError(fmt::format("campaign '{}' has no trial of {} finished on both engines yet",
                                  o.campaign, setting_name(setting)));
  }
  if (o.strategy.empty()) {
    if (have.size() == 1) return have.front();
    throw ConfigError(
        fmt::format("campaign '{}' has pairs of both strategies for {}: choose one with "
                    "--strategy adaptive or --strategy non_adaptive",
                    o.campaign, setting_name(setting)));
  }
  const auto strategy = parse_strategy(o.strategy);
  if (!strategy) {
    throw ConfigError(fmt::format("--strategy {}: expected adaptive or non_adaptive", o.strategy));
  }
  if (std::find(have.begin(), have.end(), to_string(*strategy)) == have.end()) {
    throw ConfigError(
        fmt::format("--strategy {}: campaign '{}' has no pair of its trials on both engines for "
                    "{} (it has: {})",
                    o.strategy, o.campaign, setting_name(setting), fmt::join(have, ", ")));
  }
  return to_string(*strategy);
}

// the map of one strategy's pairs: the first series ODE's trials at each offset, the second
// MuJoCo's; the title, the grid and the geometry as the setting's success map has them
render::SuccessMap engines_map(const TrialStore& store, const CampaignInfo& campaign,
                               const GraspSetting& setting, const std::vector<EngineCell>& cells,
                               const std::string& strategy) {
  render::SuccessMap map = build_success_map(store, campaign, setting);
  std::string who = strategy;
  std::replace(who.begin(), who.end(), '_', '-');
  map.title = fmt::format("{}: {}, {}: ODE vs MuJoCo", campaign.name, map.title, who);
  map.series = {"ODE", "MuJoCo", "both engines"};
  map.cells.clear();
  for (const EngineCell& c : cells) {
    render::MapCell m;
    m.offset = {c.offset_x_mm * kMmToM, c.offset_y_mm * kMmToM};
    m.adaptive_successes = c.ode_successes;
    m.adaptive_attempts = c.pairs;
    m.non_adaptive_successes = c.mujoco_successes;
    m.non_adaptive_attempts = c.pairs;
    map.cells.push_back(m);
  }
  return map;
}

}  // namespace

void add_export_image_commands(CLI::App& app, CliContext& ctx) {
  // given the export command itself, or the top: attach to an export command that another group
  // made already, else make it
  CLI::App* export_cmd = nullptr;
  if (app.get_name() == "export") {
    export_cmd = &app;
  } else {
    try {
      export_cmd = app.get_subcommand("export");
    } catch (const CLI::OptionNotFound&) {
      export_cmd = app.add_subcommand("export", "Export a campaign's results (maps as PNG)");
      export_cmd->require_subcommand(1);
    }
  }

  auto map_opts = std::make_shared<MapOptions>();
  auto* map_cmd = export_cmd->add_subcommand(
      "map", "A campaign's success-region map (Fig. 5/7) for one object, form and approach");
  add_map_options(map_cmd, *map_opts, true);
  add_engine_option(map_cmd, *map_opts);
  map_cmd->callback([&ctx, map_opts] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    const MapOptions& o = *map_opts;
    const auto [w, h] =
        o.size.empty() ? std::pair{kMapImageSize, kMapImageSize} : parse_size(o.size);
    Database db = open_for_map(o);
    const TrialStore store(db);
    const CampaignInfo campaign = store.require_campaign(o.campaign);
    const GraspSetting setting = single_setting(store, campaign, o);
    const render::CoveredAreas a = write_campaign_map(store, campaign, setting, o.out, w, h);
    ctx.out << fmt::format("wrote {} ({}x{}): {}, adaptive {:.0f} mm^2, non-adaptive {:.0f} mm^2\n",
                           o.out, w, h, setting_name(setting), a.adaptive * 1e6,
                           a.non_adaptive * 1e6);
    ctx.status = kExitOk;
  });

  auto quality_opts = std::make_shared<MapOptions>();
  auto* quality_cmd = export_cmd->add_subcommand(
      "quality",
      "A setting's grasp quality (Ferrari-Canny epsilon of the grasps held) against the offset");
  add_map_options(quality_cmd, *quality_opts, true);
  add_engine_option(quality_cmd, *quality_opts);
  quality_cmd->callback([&ctx, quality_opts] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    const MapOptions& o = *quality_opts;
    const auto [w, h] = o.size.empty() ? std::pair{1200, 800} : parse_size(o.size);
    Database db = open_for_map(o);
    const TrialStore store(db);
    const CampaignInfo campaign = store.require_campaign(o.campaign);
    const GraspSetting setting = single_setting(store, campaign, o);
    const QualityPlotCounts n = write_quality_image(store, campaign, setting, o.out, w, h);
    ctx.out << fmt::format("wrote {} ({}x{}): {}, grasps held: adaptive {}, non-adaptive {}\n",
                           o.out, w, h, setting_name(setting), n.adaptive, n.non_adaptive);
    ctx.status = kExitOk;
  });

  auto panel_opts = std::make_shared<MapOptions>();
  auto* panel_cmd = export_cmd->add_subcommand(
      "panel", "A campaign's maps side by side, ordered by finger form (2, 3, 5)");
  add_map_options(panel_cmd, *panel_opts, false);
  add_engine_option(panel_cmd, *panel_opts);
  panel_cmd->callback([&ctx, panel_opts] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    MapOptions o = *panel_opts;
    Database db = open_for_map(o);
    const TrialStore store(db);
    const CampaignInfo campaign = store.require_campaign(o.campaign);
    const auto all = store.settings(campaign.id);
    // one approach and one engine per panel: the ones asked for, else the campaign's first
    if (o.approach.empty() && !all.empty()) o.approach = all.front().approach;
    if (o.engine.empty() && !all.empty()) o.engine = all.front().engine;
    auto settings = select_settings(all, o, swept_value_filters(o.params, store, campaign));
    std::stable_sort(settings.begin(), settings.end(),
                     [](const GraspSetting& a, const GraspSetting& b) { return a.form < b.form; });
    std::vector<render::SuccessMap> maps;
    maps.reserve(settings.size());
    for (const GraspSetting& s : settings)
      maps.push_back(build_success_map(store, campaign, s));
    const int n = static_cast<int>(maps.size());
    const auto [w, h] =
        o.size.empty() ? std::pair{std::min(600 * n, 8000), 720} : parse_size(o.size);
    const std::string title = campaign.label.empty()
                                  ? campaign.name
                                  : fmt::format("{} (campaign {})", campaign.label, campaign.name);
    render::write_map_panel(maps, title, o.out, w, h);
    ctx.out << fmt::format("wrote {} ({}x{}): {} maps\n", o.out, w, h, n);
    ctx.status = kExitOk;
  });

  auto engines_opts = std::make_shared<MapOptions>();
  auto* engines_cmd = export_cmd->add_subcommand(
      "engines",
      "Where ODE and MuJoCo disagree: one setting's and strategy's map with the two engines as "
      "its series");
  add_map_options(engines_cmd, *engines_opts, true);
  engines_cmd->add_option("--strategy", engines_opts->strategy,
                          "The strategy: adaptive or non_adaptive (needed when the setting's "
                          "pairs have both)");
  engines_cmd->callback([&ctx, engines_opts] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    MapOptions o = *engines_opts;
    const auto [w, h] =
        o.size.empty() ? std::pair{kMapImageSize, kMapImageSize} : parse_size(o.size);
    Database db = open_for_map(o);
    const TrialStore store(db);
    const CampaignInfo campaign = store.require_campaign(o.campaign);
    if (campaign.placement != "grid") {
      throw ConfigError(fmt::format(
          "campaign '{}' places objects at random, not on a grid: a success map needs a grid "
          "campaign",
          campaign.name));
    }
    const std::vector<EnginePair> pairs = store.engine_pairs(campaign.id);
    if (pairs.empty()) throw ConfigError(no_engine_pairs(store, campaign));
    o.engine = "ode";  // the pairs name their setting by its ODE trial
    const GraspSetting setting = single_setting(store, campaign, o);
    const std::string strategy = engines_strategy(pairs, setting, o);
    EngineCounts counts;
    const auto cells = engine_cells(pairs, setting, strategy, &counts);
    render::write_success_map(engines_map(store, campaign, setting, cells, strategy), o.out, w, h);
    ctx.out << fmt::format("wrote {} ({}x{}): {} {}, ode vs mujoco on {} pairs: {}\n", o.out, w, h,
                           setting_name(setting), strategy, counts.pairs(),
                           engine_counts_text(counts));
    ctx.status = kExitOk;
  });
}

}  // namespace graspctl
