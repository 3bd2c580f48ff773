#include "trials/engine_agreement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "trials/statistics.hpp"

namespace graspctl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "non_adaptive" as the summary's text says it
std::string strategy_text(std::string s) {
  std::replace(s.begin(), s.end(), '_', '-');
  return s;
}

std::string pairs_text(int n) {
  return fmt::format("{} pair{}", n, n == 1 ? "" : "s");
}

std::string outcome_text(bool success, const std::string& reason) {
  if (success) return "success";
  return reason.empty() ? "failure" : "failure: " + reason;
}

nlohmann::json real_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json counts_json(const EngineCounts& c) {
  const std::string why = kappa_undefined_reason(c);
  return {{"pairs", c.pairs()},
          {"both", c.both},
          {"ode_only", c.ode_only},
          {"mujoco_only", c.mujoco_only},
          {"neither", c.neither},
          {"agreement", real_or_null(agreement_rate(c))},
          {"kappa", real_or_null(cohen_kappa(c))},
          {"kappa_undefined", why.empty() ? nlohmann::json(nullptr) : nlohmann::json(why)},
          {"mcnemar_p", engine_mcnemar_p(c)}};
}

nlohmann::json setting_json(const GraspSetting& g) {
  return {{"object", g.object},
          {"form", g.form},
          {"approach", g.approach},
          {"params", nlohmann::json::parse(g.params)}};
}

nlohmann::json pair_json(const EnginePair& p) {
  nlohmann::json j = setting_json(p.setting);
  j["strategy"] = p.strategy;
  j["offset_x_mm"] = p.offset_x_mm;
  j["offset_y_mm"] = p.offset_y_mm;
  j["repetition"] = p.repetition;
  j["seed"] = p.seed;
  j["ode_trial_id"] = p.ode_trial_id;
  j["mujoco_trial_id"] = p.mujoco_trial_id;
  j["ode_outcome"] = p.ode_success ? "success" : "failure";
  j["mujoco_outcome"] = p.mujoco_success ? "success" : "failure";
  j["ode_reason"] = p.ode_reason;
  j["mujoco_reason"] = p.mujoco_reason;
  return j;
}

std::string pair_text(const EnginePair& p) {
  return fmt::format(
      "{}, {}, offset ({:g}, {:g}) mm, repetition {}, seed {}: ode {} (trial {}), mujoco {} "
      "(trial {})",
      setting_text(p.setting), strategy_text(p.strategy), p.offset_x_mm, p.offset_y_mm,
      p.repetition, p.seed, outcome_text(p.ode_success, p.ode_reason), p.ode_trial_id,
      outcome_text(p.mujoco_success, p.mujoco_reason), p.mujoco_trial_id);
}

std::string disagreements_text(const std::vector<EnginePair>& pairs, int listed) {
  if (pairs.empty()) return "";
  std::string out =
      fmt::format("  engines disagree on {}:\n", pairs_text(static_cast<int>(pairs.size())));
  const std::size_t shown = std::min(pairs.size(), static_cast<std::size_t>(std::max(listed, 0)));
  for (std::size_t i = 0; i < shown; ++i)
    out += "    " + pair_text(pairs[i]) + "\n";
  if (shown < pairs.size())
    out += fmt::format("    ... and {} more (graspctl summary --json lists them all)\n",
                       pairs.size() - shown);
  return out;
}

}  // namespace

void EngineCounts::add(bool ode_success, bool mujoco_success) noexcept {
  if (ode_success && mujoco_success)
    ++both;
  else if (ode_success)
    ++ode_only;
  else if (mujoco_success)
    ++mujoco_only;
  else
    ++neither;
}

double agreement_rate(const EngineCounts& c) noexcept {
  return c.pairs() > 0 ? static_cast<double>(c.agreeing()) / c.pairs() : kNaN;
}

double cohen_kappa(const EngineCounts& c) noexcept {
  // times n^2: po = n (a + d), pe = (a + b)(a + c) + (c + d)(b + d); exact in 64 bits for any
  // count an int holds
  const std::int64_t n = c.pairs();
  const std::int64_t ode = c.both + c.ode_only;
  const std::int64_t mujoco = c.both + c.mujoco_only;
  const std::int64_t po = n * c.agreeing();
  const std::int64_t pe = ode * mujoco + (n - ode) * (n - mujoco);
  if (n == 0 || pe == n * n) return kNaN;
  return static_cast<double>(po - pe) / static_cast<double>(n * n - pe);
}

double engine_mcnemar_p(const EngineCounts& c) {
  return mcnemar_exact_p(c.ode_only, c.mujoco_only);
}

std::string kappa_undefined_reason(const EngineCounts& c) {
  if (c.pairs() == 0) return "no pairs";
  if (!std::isnan(cohen_kappa(c))) return "";
  // pe = 1 only where both engines give one and the same outcome throughout
  return c.both > 0 ? "both engines always succeed" : "both engines always fail";
}

EngineAgreement engine_agreement(const std::vector<EnginePair>& pairs, int error_pairs) {
  EngineAgreement a;
  a.error_pairs = error_pairs;
  for (const EnginePair& p : pairs) {
    a.overall.add(p.ode_success, p.mujoco_success);
    if (p.ode_success != p.mujoco_success) a.disagreements.push_back(p);
    auto s = std::find_if(a.settings.begin(), a.settings.end(),
                          [&](const SettingAgreement& e) { return e.setting == p.setting; });
    if (s == a.settings.end()) {
      a.settings.push_back({p.setting, {}, {}});
      s = a.settings.end() - 1;
    }
    s->pooled.add(p.ode_success, p.mujoco_success);
    auto t = std::find_if(s->strategies.begin(), s->strategies.end(),
                          [&](const auto& e) { return e.first == p.strategy; });
    if (t == s->strategies.end()) {
      s->strategies.emplace_back(p.strategy, EngineCounts{});
      t = s->strategies.end() - 1;
    }
    t->second.add(p.ode_success, p.mujoco_success);
  }
  return a;
}

std::vector<EngineCell> engine_cells(const std::vector<EnginePair>& pairs,
                                     const GraspSetting& setting, const std::string& strategy,
                                     EngineCounts* counts) {
  std::vector<EngineCell> cells;
  for (const EnginePair& p : pairs) {
    if (!(p.setting == setting) || p.strategy != strategy) continue;
    if (counts != nullptr) counts->add(p.ode_success, p.mujoco_success);
    // the offsets are the plan's grid values, stored as they were planned: equal exactly
    auto c = std::find_if(cells.begin(), cells.end(), [&](const EngineCell& e) {
      return e.offset_x_mm == p.offset_x_mm && e.offset_y_mm == p.offset_y_mm;
    });
    if (c == cells.end()) {
      cells.push_back({p.offset_x_mm, p.offset_y_mm, 0, 0, 0});
      c = cells.end() - 1;
    }
    ++c->pairs;
    c->ode_successes += p.ode_success;
    c->mujoco_successes += p.mujoco_success;
  }
  return cells;
}

std::string engine_counts_text(const EngineCounts& c) {
  const double kappa = cohen_kappa(c);
  return fmt::format("agree {} ({}), {}, only ode {}, only mujoco {}, exact McNemar p = {}",
                     c.agreeing(), percent_text(agreement_rate(c)),
                     std::isnan(kappa)
                         ? fmt::format("kappa undefined ({})", kappa_undefined_reason(c))
                         : fmt::format("kappa {:.2f}", kappa),
                     c.ode_only, c.mujoco_only, p_value_text(engine_mcnemar_p(c)));
}

std::string engine_agreement_text(const EngineAgreement& a, int listed) {
  std::string out;
  if (a.overall.pairs() == 0)
    out += "  engines: ode vs mujoco: no pair of trials finished on both without an error\n";
  else
    out += fmt::format("  engines: ode vs mujoco on {}: {}\n", pairs_text(a.overall.pairs()),
                       engine_counts_text(a.overall));
  for (const SettingAgreement& s : a.settings) {
    const std::string name = setting_text(s.setting);
    out += fmt::format("  engines {}: {}: {}\n", name, pairs_text(s.pooled.pairs()),
                       engine_counts_text(s.pooled));
    if (s.strategies.size() < 2) continue;  // the setting's line says it all
    for (const auto& [strategy, c] : s.strategies)
      out += fmt::format("  engines {} {}: {}: {}\n", name, strategy_text(strategy),
                         pairs_text(c.pairs()), engine_counts_text(c));
  }
  if (a.error_pairs > 0)
    out +=
        fmt::format("  engines: {} left out, an error on either side\n", pairs_text(a.error_pairs));
  return out + disagreements_text(a.disagreements, listed);
}

nlohmann::json engine_agreement_json(const EngineAgreement& a) {
  nlohmann::json j = counts_json(a.overall);
  j["engines"] = {"ode", "mujoco"};
  j["error_pairs"] = a.error_pairs;
  j["settings"] = nlohmann::json::array();
  for (const SettingAgreement& s : a.settings) {
    nlohmann::json e = counts_json(s.pooled);
    e.update(setting_json(s.setting));
    e["strategies"] = nlohmann::json::array();
    for (const auto& [strategy, c] : s.strategies) {
      nlohmann::json t = counts_json(c);
      t["strategy"] = strategy;
      e["strategies"].push_back(t);
    }
    j["settings"].push_back(e);
  }
  j["disagreements"] = nlohmann::json::array();
  for (const EnginePair& p : a.disagreements)
    j["disagreements"].push_back(pair_json(p));
  return j;
}

}  // namespace graspctl
