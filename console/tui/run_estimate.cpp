#include "console/tui/run_estimate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "trials/backend.hpp"
#include "trials/campaign_start.hpp"

namespace graspctl::tui {
namespace {

using PaceKey = std::pair<int, std::string>;  // form, engine

// "ode", "mujoco" or "a real hand"
std::string on_what(const PaceKey& key) {
  return key.second.empty() ? std::string("a real hand") : key.second;
}

std::string join(const std::vector<std::string>& parts, std::string_view sep) {
  std::string out;
  for (const std::string& p : parts)
    out += (out.empty() ? "" : std::string(sep)) + p;
  return out;
}

std::string placement_text(const Campaign& c) {
  if (const auto* g = std::get_if<GridPlacement>(&c.placement)) {
    return fmt::format("grid x {:g} .. {:g} mm, y {:g} .. {:g} mm, step {:g} mm", g->x_min_mm,
                       g->x_max_mm, g->y_min_mm, g->y_max_mm, g->step_mm);
  }
  const auto& r = std::get<RandomPlacement>(c.placement);
  return r.across_mm > 0.0
             ? fmt::format("{} random placements in a {:g} x {:g} mm ellipse", r.count, r.radius_mm,
                           r.across_mm)
             : fmt::format("{} random placements within {:g} mm", r.count, r.radius_mm);
}

}  // namespace

RunEstimate estimate_run(const std::vector<PlannedTrial>& trials,
                         const std::vector<TrialPace>& paces, int workers) {
  RunEstimate out;
  out.workers = std::max(1, workers);
  std::map<PaceKey, int> planned;
  for (const PlannedTrial& t : trials)
    ++planned[{t.form, t.engine}];
  double total = 0.0;
  int known = 0;
  std::vector<std::string> used;
  for (const auto& entry : planned) {
    const PaceKey& key = entry.first;
    const int count = entry.second;
    const auto pace = std::find_if(paces.begin(), paces.end(), [&key](const TrialPace& p) {
      return p.form == key.first && p.engine == key.second && p.trials > 0;
    });
    if (pace == paces.end()) {
      out.basis = fmt::format("no estimate: no stored trial of a {}-finger grasp on {} to go by",
                              key.first, on_what(key));
      return out;
    }
    total += count * pace->mean_wall_s;
    known += pace->trials;
    used.push_back(
        fmt::format("{}-finger on {} {:.2f} s", key.first, on_what(key), pace->mean_wall_s));
  }
  if (planned.empty()) {
    out.seconds = 0.0;
    return out;
  }
  out.seconds = total / out.workers;
  out.basis = fmt::format("from {} stored trials: {} each", known, join(used, ", "));
  return out;
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s >= 3600) return fmt::format("{} h {} min", s / 3600, (s % 3600 + 30) / 60);
  if (s >= 60) return fmt::format("{} min {} s", s / 60, s % 60);
  return fmt::format("{} s", s);
}

std::vector<std::string> run_summary(const Campaign& campaign,
                                     const std::vector<TrialPace>& paces) {
  const std::vector<PlannedTrial> trials = campaign.expand();
  std::vector<std::string> grasps;
  for (const CampaignGrasp& g : campaign.grasps)
    grasps.push_back(fmt::format("{} {}-finger {}", g.object, g.form, to_string(g.approach)));
  std::vector<std::string> strategies;
  for (Strategy s : campaign.strategies)
    strategies.emplace_back(to_string(s));
  std::vector<std::string> engines;
  for (Engine e : campaign.engines)
    engines.emplace_back(to_string(e));
  CampaignStart start;
  start.real_hand = is_real_hand(campaign.backend);
  start.progress.planned = static_cast<int>(trials.size());
  const RunEstimate estimate = estimate_run(trials, paces, campaign_workers(start, 0).workers);
  std::vector<std::string> lines{
      fmt::format("Run campaign {}: {} trial{}?", campaign.name, trials.size(),
                  trials.size() == 1 ? "" : "s"),
      join(grasps, ", "),
      fmt::format(
          "{}; {}; {}{}", join(strategies, " and "),
          start.real_hand ? campaign.backend : join(engines, " and "), placement_text(campaign),
          campaign.repetitions > 1 ? fmt::format(", {} repetitions", campaign.repetitions) : ""),
  };
  if (!campaign.sweep.empty())
    lines.push_back(
        fmt::format("{} combinations of swept values", campaign.sweep_combinations_count()));
  const std::string on =
      fmt::format("on {} worker{}", estimate.workers, estimate.workers == 1 ? "" : "s");
  lines.push_back(
      estimate.seconds
          ? fmt::format("About {} {} ({})", format_duration(*estimate.seconds), on, estimate.basis)
          : fmt::format("Runs {}; {}", on, estimate.basis));
  return lines;
}

}  // namespace graspctl::tui
