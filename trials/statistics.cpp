#include "trials/statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

constexpr double kHalf = 0.5;  // a cell counts as covered at a success rate of at least 50%

bool covered(const StrategyTally& t) {
  return t.attempts() > 0 && success_rate(t) >= kHalf;
}

const StrategyTally& of(const MapCell& c, bool adaptive) {
  return adaptive ? c.adaptive : c.non_adaptive;
}

// walk out from the centre along one direction of one axis
std::optional<double> walk(const std::vector<MapCell>& cells, bool adaptive, bool along_x,
                           int sign) {
  if (cells.empty()) return std::nullopt;
  auto across = [&](const MapCell& c) { return along_x ? c.offset_y_mm : c.offset_x_mm; };
  auto along = [&](const MapCell& c) { return along_x ? c.offset_x_mm : c.offset_y_mm; };
  // the row (or column) nearest to the axis
  double nearest = std::numeric_limits<double>::infinity();
  for (const MapCell& c : cells)
    nearest = std::min(nearest, std::abs(across(c)));
  std::vector<const MapCell*> line;
  for (const MapCell& c : cells)
    if (std::abs(std::abs(across(c)) - nearest) < 1e-9 && across(c) <= nearest + 1e-9 &&
        sign * along(c) >= -1e-9)
      line.push_back(&c);
  // with cells at +d and -d equally near the axis, take the one on the positive side
  std::sort(line.begin(), line.end(), [&](const MapCell* a, const MapCell* b) {
    if (std::abs(along(*a) - along(*b)) > 1e-9) return sign * along(*a) < sign * along(*b);
    return across(*a) > across(*b);
  });
  std::optional<double> reached;
  double last_along = std::numeric_limits<double>::quiet_NaN();
  for (const MapCell* c : line) {
    if (std::abs(along(*c) - last_along) < 1e-9) continue;  // the twin row's cell
    last_along = along(*c);
    if (!covered(of(*c, adaptive))) break;
    reached = std::abs(along(*c));
  }
  return reached;
}

std::string tally_text(std::string_view name, const StrategyTally& t, const Interval& ci) {
  if (t.attempts() == 0) return fmt::format("{} 0/0", name);
  return fmt::format("{} {}/{} ({}, 95% CI {:.1f}-{:.1f}%)", name, t.successes, t.attempts(),
                     percent_text(success_rate(t)), ci.lower * 100.0, ci.upper * 100.0);
}

std::string mm_or_none(const std::optional<double>& v) {
  return v ? fmt::format("{:g}", *v) : "none";
}

nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json tolerated_json(const ToleratedOffsets& t) {
  return {{"plus_x_mm", opt(t.plus_x)},
          {"minus_x_mm", opt(t.minus_x)},
          {"plus_y_mm", opt(t.plus_y)},
          {"minus_y_mm", opt(t.minus_y)}};
}

// the quality's fields of a summary's CSV row, after a comma; empty fields where not measured
std::string quality_csv(const StrategyQuality* q) {
  if (q == nullptr) return ",,,,,,,";
  const auto real = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; };
  const bool tested = !q->disturbance.empty();
  return fmt::format(",{},{},{},{},{},{},{}", real(q->epsilon.median), real(q->epsilon.q1),
                     real(q->epsilon.q3), q->epsilon.n, q->disturbance,
                     tested ? std::to_string(q->passed) : "",
                     tested ? std::to_string(q->tested) : "");
}

nlohmann::json tally_json(const StrategyTally& t, const Interval& ci) {
  const double rate = success_rate(t);
  return {{"successes", t.successes},
          {"attempts", t.attempts()},
          {"failures", t.failures},
          {"errors", t.errors},
          {"planned", t.planned},
          {"rate", std::isfinite(rate) ? nlohmann::json(rate) : nlohmann::json(nullptr)},
          {"ci95", {ci.lower, ci.upper}}};
}

// the tallies of one strategy added into another
void add(StrategyTally& total, const StrategyTally& t) {
  total.planned += t.planned;
  total.successes += t.successes;
  total.failures += t.failures;
  total.errors += t.errors;
}

void add(PairedCounts& counts, const TrialStore::Pair& p) {
  if (p.adaptive_success && p.non_adaptive_success)
    ++counts.both;
  else if (p.adaptive_success)
    ++counts.adaptive_only;
  else if (p.non_adaptive_success)
    ++counts.non_adaptive_only;
  else
    ++counts.neither;
}

std::string sentence(const StrategyTally& adaptive, const Interval& adaptive_ci,
                     const StrategyTally& non_adaptive, const Interval& non_adaptive_ci,
                     const PairedCounts& paired) {
  return fmt::format(
      "{} versus {}, exact McNemar p = {} ({} pairs, {} only adaptive, {} only "
      "non-adaptive)",
      tally_text("adaptive", adaptive, adaptive_ci),
      tally_text("non-adaptive", non_adaptive, non_adaptive_ci), p_value_text(paired.p_value()),
      paired.pairs(), paired.adaptive_only, paired.non_adaptive_only);
}

nlohmann::json paired_json(const PairedCounts& p) {
  return {{"pairs", p.pairs()},
          {"both", p.both},
          {"adaptive_only", p.adaptive_only},
          {"non_adaptive_only", p.non_adaptive_only},
          {"neither", p.neither},
          {"mcnemar_p", p.p_value()}};
}

// an engine as the summary's JSON says it: null for a real hand's trials, which have none
nlohmann::json engine_json(const std::string& engine) {
  return engine.empty() ? nlohmann::json(nullptr) : nlohmann::json(engine);
}

// whether the settings' engines need saying: any that is not ODE (nor a real hand's none)
bool names_engines(const CampaignSummary& s) {
  return std::any_of(s.rows.begin(), s.rows.end(), [](const SummaryRow& r) {
    return !r.setting.engine.empty() && r.setting.engine != "ode";
  });
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// the engine cross-check's fields that end every CSV row; empty on a strategy's row
std::string engine_counts_csv(const EngineCounts* c) {
  if (c == nullptr) return ",,,,,,,";
  const auto real = [](double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : ""; };
  return fmt::format("{},{},{},{},{},{},{},{:.6g}", c->pairs(), c->both, c->ode_only,
                     c->mujoco_only, c->neither, real(agreement_rate(*c)), real(cohen_kappa(*c)),
                     engine_mcnemar_p(*c));
}

// one "engines" row of the CSV: the setting (none: the whole campaign) and the strategy (empty:
// pooled) in their columns, the pairs left out for an error in errors (the whole campaign's row
// only), the columns of a strategy's row left empty, then the cross-check's
std::string engines_csv_row(const CampaignInfo& campaign, const GraspSetting* g,
                            std::string_view strategy, const EngineCounts& c,
                            std::optional<int> error_pairs) {
  const std::string setting =
      g ? fmt::format("{},{},{}", csv_field(g->object), g->form, g->approach) : ",,";
  return fmt::format("{},{},{},{},,,{},,,,,,,,,,{},,,,,,,,,engines,{}\n", csv_field(campaign.name),
                     campaign.revision, setting, strategy,
                     error_pairs ? std::to_string(*error_pairs) : "", g ? csv_field(g->params) : "",
                     engine_counts_csv(&c));
}

std::string engines_csv(const CampaignInfo& campaign, const EngineAgreement& a) {
  std::string out = engines_csv_row(campaign, nullptr, "", a.overall, a.error_pairs);
  for (const SettingAgreement& s : a.settings) {
    out += engines_csv_row(campaign, &s.setting, "", s.pooled, std::nullopt);
    for (const auto& [strategy, c] : s.strategies)
      out += engines_csv_row(campaign, &s.setting, strategy, c, std::nullopt);
  }
  return out;
}

}  // namespace

std::string setting_text(const GraspSetting& g) {
  const std::string swept = params_label(g.params);
  const bool other_engine = !g.engine.empty() && g.engine != "ode";
  return fmt::format("{}, {} fingers, {}{}{}", g.object, g.form, g.approach,
                     swept.empty() ? "" : ", " + swept, other_engine ? " on " + g.engine : "");
}

std::string percent_text(double rate) {
  return std::isfinite(rate) ? fmt::format("{:.1f}%", rate * 100.0) : "-";
}

std::string p_value_text(double p) {
  return p < 1e-4 ? fmt::format("{:.2e}", p) : fmt::format("{:.4f}", p);
}

Interval wilson_interval(int successes, int attempts, double z) {
  if (successes < 0 || attempts < 0 || successes > attempts)
    throw ConfigError(fmt::format("wilson_interval: {} successes of {} attempts is impossible",
                                  successes, attempts));
  if (attempts == 0) return {0.0, 1.0};
  const double n = attempts;
  const double p = successes / n;
  const double z2 = z * z;
  const double centre = p + z2 / (2.0 * n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  const double denom = 1.0 + z2 / n;
  return {std::max(0.0, (centre - half) / denom), std::min(1.0, (centre + half) / denom)};
}

double mcnemar_exact_p(int b, int c) {
  if (b < 0 || c < 0) throw ConfigError("mcnemar_exact_p: negative counts");
  const int n = b + c;
  if (n == 0) return 1.0;
  const int k = std::min(b, c);
  // sum of binomial(n, i) / 2^n for i <= k, in logs so that large n neither overflows nor
  // underflows
  const double log_half_n = n * std::log(0.5);
  double sum = 0.0;
  for (int i = 0; i <= k; ++i) {
    const double log_c = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0);
    sum += std::exp(log_c + log_half_n);
  }
  return std::min(1.0, 2.0 * sum);
}

std::optional<double> AreaComparison::ratio() const noexcept {
  if (non_adaptive_mm2 <= 0.0) return std::nullopt;
  return adaptive_mm2 / non_adaptive_mm2;
}

std::optional<double> AreaComparison::increase_percent() const noexcept {
  if (auto r = ratio()) return (*r - 1.0) * 100.0;
  return std::nullopt;
}

double success_rate(const StrategyTally& t) noexcept {
  return t.attempts() > 0 ? static_cast<double>(t.successes) / t.attempts()
                          : std::numeric_limits<double>::quiet_NaN();
}

double covered_area_mm2(const std::vector<MapCell>& cells, bool adaptive) {
  double area = 0.0;
  for (const MapCell& c : cells)
    if (covered(of(c, adaptive))) area += c.step_mm * c.step_mm;
  return area;
}

ToleratedOffsets tolerated_offsets(const std::vector<MapCell>& cells, bool adaptive) {
  return {walk(cells, adaptive, true, +1), walk(cells, adaptive, true, -1),
          walk(cells, adaptive, false, +1), walk(cells, adaptive, false, -1)};
}

CampaignSummary summarize(const TrialStore& store, const CampaignInfo& campaign) {
  CampaignSummary s;
  s.progress = store.progress(campaign.id);
  // a campaign with a [sweep] is summarised per combination of swept values too, and one of
  // several engines per engine: the overall tallies count the first engine's trials only
  const auto swept = store.swept_values(campaign.id);
  const std::vector<GraspSetting> settings = store.settings(campaign.id);
  for (const GraspSetting& g : settings)
    if (g.engine != settings.front().engine) s.engine = settings.front().engine;
  const bool per_engine = !s.engine.empty();
  auto value_of = [&](const GraspSetting& g) -> ValueSummary* {
    if (swept.empty() && !per_engine) return nullptr;
    const std::string engine = per_engine ? g.engine : "";
    auto it = std::find_if(s.values.begin(), s.values.end(), [&](const ValueSummary& v) {
      return v.params == g.params && v.engine == engine;
    });
    if (it == s.values.end()) {
      ValueSummary v;
      v.params = g.params;
      v.engine = engine;
      s.values.push_back(std::move(v));
      it = s.values.end() - 1;
    }
    return &*it;
  };
  const auto overall = [&](const GraspSetting& g) { return !per_engine || g.engine == s.engine; };
  for (const auto& [setting, tally] : store.tallies(campaign.id)) {
    s.rows.push_back({setting, tally, wilson_interval(tally.successes, tally.attempts())});
    const bool adaptive = tally.strategy == "adaptive";
    if (overall(setting)) add(adaptive ? s.adaptive : s.non_adaptive, tally);
    if (ValueSummary* v = value_of(setting)) add(adaptive ? v->adaptive : v->non_adaptive, tally);
  }
  for (ValueSummary& v : s.values) {
    v.adaptive_ci = wilson_interval(v.adaptive.successes, v.adaptive.attempts());
    v.non_adaptive_ci = wilson_interval(v.non_adaptive.successes, v.non_adaptive.attempts());
  }
  s.judges = store.judges(campaign.id);
  s.adaptive_ci = wilson_interval(s.adaptive.successes, s.adaptive.attempts());
  s.non_adaptive_ci = wilson_interval(s.non_adaptive.successes, s.non_adaptive.attempts());

  const auto pairs = store.pairs(campaign.id);
  for (const auto& p : pairs)
    if (ValueSummary* v = value_of(p.setting)) add(v->paired, p);
  const bool grid = campaign.placement == "grid";
  const bool both = s.adaptive.planned > 0 && s.non_adaptive.planned > 0;
  const std::vector<QualityRecord> quality = store.quality_records(campaign.id);
  for (const GraspSetting& g : settings) {
    SettingSummary ss;
    ss.setting = g;
    if (SettingQuality q = setting_quality(quality, g); q.measured()) ss.quality = std::move(q);
    for (const auto& p : pairs) {
      if (!(p.setting == g)) continue;
      add(ss.paired, p);
      if (overall(g)) add(s.paired, p);
    }
    if (grid) {
      const auto cells = store.success_map(campaign.id, g);
      if (s.adaptive.planned > 0) ss.adaptive_tolerated = tolerated_offsets(cells, true);
      if (s.non_adaptive.planned > 0) ss.non_adaptive_tolerated = tolerated_offsets(cells, false);
      if (both)
        ss.area = AreaComparison{covered_area_mm2(cells, true), covered_area_mm2(cells, false)};
    }
    s.settings.push_back(std::move(ss));
  }
  const std::vector<EnginePair> engine_pairs = store.engine_pairs(campaign.id);
  const int engine_errors = store.engine_pair_errors(campaign.id);
  if (!engine_pairs.empty() || engine_errors > 0)
    s.engines = engine_agreement(engine_pairs, engine_errors);
  return s;
}

std::string value_label(const ValueSummary& v) {
  std::string swept = params_label(v.params);
  if (v.engine.empty()) return swept;
  return swept.empty() ? "on " + v.engine : swept + " on " + v.engine;
}

std::string paired_sentence(const CampaignSummary& s) {
  return sentence(s.adaptive, s.adaptive_ci, s.non_adaptive, s.non_adaptive_ci, s.paired);
}

std::string paired_sentence(const ValueSummary& v) {
  return sentence(v.adaptive, v.adaptive_ci, v.non_adaptive, v.non_adaptive_ci, v.paired);
}

std::string summary_text(const std::vector<CampaignSummary>& summaries) {
  std::string out;
  for (const CampaignSummary& s : summaries) {
    const CampaignInfo& c = s.progress.campaign;
    out += fmt::format("campaign {} (revision {}{}): {} of {} trials done, backend {}\n", c.name,
                       c.revision, c.label.empty() ? "" : ", " + c.label, s.progress.done,
                       s.progress.planned, c.backend);
    // a campaign with a sweep says each row's swept values in a last column, one on another
    // engine than ODE each row's engine before them
    const bool swept = std::any_of(s.values.begin(), s.values.end(),
                                   [](const ValueSummary& v) { return v.params != "{}"; });
    const bool engines = names_engines(s);
    auto last_columns = [&](std::string_view engine, std::string_view values) {
      if (!engines) return swept ? fmt::format("  {}", values) : std::string();
      return swept ? fmt::format("  {:<6}  {}", engine, values) : fmt::format("  {}", engine);
    };
    out += fmt::format("  {:<14} {:>4} {:<5} {:<13} {:>9} {:>7}  {:<15} {:>6}{}\n", "object",
                       "form", "appr.", "strategy", "successes", "rate", "95% CI", "errors",
                       last_columns("engine", "swept values"));
    for (const SummaryRow& r : s.rows) {
      const std::string ci =
          r.tally.attempts() > 0
              ? fmt::format("{:.1f}-{:.1f}%", r.ci.lower * 100.0, r.ci.upper * 100.0)
              : "-";
      out += fmt::format("  {:<14} {:>4} {:<5} {:<13} {:>9} {:>7}  {:<15} {:>6}{}\n",
                         r.setting.object, r.setting.form, r.setting.approach, r.tally.strategy,
                         fmt::format("{}/{}", r.tally.successes, r.tally.attempts()),
                         percent_text(success_rate(r.tally)), ci, r.tally.errors,
                         last_columns(r.setting.engine, params_label(r.setting.params)));
    }
    for (const SettingSummary& ss : s.settings) {
      const std::string name = setting_text(ss.setting);
      if (ss.area) {
        const auto inc = ss.area->increase_percent();
        out += fmt::format("  area {}: adaptive {:g} mm^2, non-adaptive {:g} mm^2, ratio {}{}\n",
                           name, ss.area->adaptive_mm2, ss.area->non_adaptive_mm2,
                           ss.area->ratio() ? fmt::format("{:.2f}", *ss.area->ratio()) : "-",
                           inc ? fmt::format(" ({:+.0f}%)", *inc) : "");
      }
      auto line = [&](std::string_view who, const std::optional<ToleratedOffsets>& t) {
        if (!t) return;
        out += fmt::format("  tolerated {} {} [mm]: +x {}, -x {}, +y {}, -y {}\n", name, who,
                           mm_or_none(t->plus_x), mm_or_none(t->minus_x), mm_or_none(t->plus_y),
                           mm_or_none(t->minus_y));
      };
      line("adaptive", ss.adaptive_tolerated);
      line("non-adaptive", ss.non_adaptive_tolerated);
      if (ss.quality) out += quality_text(*ss.quality, name);
    }
    if (s.engines) out += engine_agreement_text(*s.engines, kListedDisagreements);
    const bool both = s.adaptive.planned > 0 && s.non_adaptive.planned > 0;
    if (both && !s.values.empty()) {
      out += fmt::format("  per {}, over every grasp:\n", !swept ? "engine"
                                                          : s.engine.empty()
                                                              ? "swept value"
                                                              : "engine and swept value");
      for (const ValueSummary& v : s.values)
        out += fmt::format("    {}: {}\n", value_label(v), paired_sentence(v));
    }
    // on several engines the per-engine lines above already say it, the first engine's included
    if (both && s.engine.empty()) out += "  " + paired_sentence(s) + "\n";
    if (!s.judges.empty()) {
      std::string who;
      for (const auto& [name, n] : s.judges)
        who +=
            fmt::format("{}{} ({} trial{})", who.empty() ? "" : ", ", name, n, n == 1 ? "" : "s");
      out += "  judged by the operator: " + who + "\n";
    }
  }
  return out;
}

std::string summary_json(const std::vector<CampaignSummary>& summaries) {
  nlohmann::json all = nlohmann::json::array();
  for (const CampaignSummary& s : summaries) {
    const CampaignInfo& c = s.progress.campaign;
    nlohmann::json j;
    j["campaign"] = c.name;
    j["revision"] = c.revision;
    j["label"] = c.label;
    j["backend"] = c.backend;
    j["placement"] = c.placement;
    j["planned"] = s.progress.planned;
    j["done"] = s.progress.done;
    j["judged_by"] = nlohmann::json::object();
    for (const auto& [name, n] : s.judges)
      j["judged_by"][name] = n;
    j["rows"] = nlohmann::json::array();
    for (const SummaryRow& r : s.rows) {
      nlohmann::json row = tally_json(r.tally, r.ci);
      row["object"] = r.setting.object;
      row["form"] = r.setting.form;
      row["approach"] = r.setting.approach;
      row["params"] = nlohmann::json::parse(r.setting.params);
      row["engine"] = engine_json(r.setting.engine);
      row["strategy"] = r.tally.strategy;
      j["rows"].push_back(row);
    }
    j["settings"] = nlohmann::json::array();
    for (const SettingSummary& ss : s.settings) {
      nlohmann::json e = {{"object", ss.setting.object},
                          {"form", ss.setting.form},
                          {"approach", ss.setting.approach},
                          {"params", nlohmann::json::parse(ss.setting.params)},
                          {"engine", engine_json(ss.setting.engine)},
                          {"pairs", ss.paired.pairs()},
                          {"adaptive_only", ss.paired.adaptive_only},
                          {"non_adaptive_only", ss.paired.non_adaptive_only},
                          {"mcnemar_p", ss.paired.p_value()}};
      if (ss.area)
        e["area"] = {{"adaptive_mm2", ss.area->adaptive_mm2},
                     {"non_adaptive_mm2", ss.area->non_adaptive_mm2},
                     {"ratio", opt(ss.area->ratio())},
                     {"increase_percent", opt(ss.area->increase_percent())}};
      if (ss.adaptive_tolerated) e["tolerated_adaptive"] = tolerated_json(*ss.adaptive_tolerated);
      if (ss.non_adaptive_tolerated)
        e["tolerated_non_adaptive"] = tolerated_json(*ss.non_adaptive_tolerated);
      if (ss.quality) e["quality"] = quality_json(*ss.quality);
      j["settings"].push_back(e);
    }
    j["adaptive"] = tally_json(s.adaptive, s.adaptive_ci);
    j["non_adaptive"] = tally_json(s.non_adaptive, s.non_adaptive_ci);
    j["paired"] = paired_json(s.paired);
    // the engine the overall tallies count, on a campaign of several; null on one
    j["overall_engine"] = s.engine.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.engine);
    const bool both = s.adaptive.planned > 0 && s.non_adaptive.planned > 0;
    if (both) j["comparison"] = paired_sentence(s);
    // per combination of swept values, over every grasp (empty without a sweep)
    j["sweep"] = nlohmann::json::array();
    for (const ValueSummary& v : s.values) {
      nlohmann::json e = {
          {"params", nlohmann::json::parse(v.params)},
          {"label", value_label(v)},
          {"engine", v.engine.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.engine)},
          {"adaptive", tally_json(v.adaptive, v.adaptive_ci)},
          {"non_adaptive", tally_json(v.non_adaptive, v.non_adaptive_ci)},
          {"paired", paired_json(v.paired)}};
      if (both) e["comparison"] = paired_sentence(v);
      j["sweep"].push_back(e);
    }
    j["engines"] = s.engines ? engine_agreement_json(*s.engines) : nlohmann::json(nullptr);
    all.push_back(j);
  }
  return all.dump(2) + "\n";
}

std::string summary_csv(const std::vector<CampaignSummary>& summaries) {
  std::string out =
      "campaign,revision,object,form,approach,strategy,successes,attempts,errors,planned,rate,"
      "ci95_lower,ci95_upper,area_mm2,tolerated_plus_x_mm,tolerated_minus_x_mm,"
      "tolerated_plus_y_mm,tolerated_minus_y_mm,params,epsilon_median,epsilon_q1,epsilon_q3,"
      "epsilon_n,disturbance,disturbance_passed,disturbance_tested,engine,kind,engine_pairs,"
      "both_succeed,only_ode,only_mujoco,both_fail,agreement,kappa,engines_mcnemar_p\n";
  auto num = [](const std::optional<double>& v) { return v ? fmt::format("{:g}", *v) : ""; };
  for (const CampaignSummary& s : summaries) {
    for (const SummaryRow& r : s.rows) {
      const bool adaptive = r.tally.strategy == "adaptive";
      std::optional<double> area;
      std::optional<ToleratedOffsets> tol;
      const StrategyQuality* quality = nullptr;
      for (const SettingSummary& ss : s.settings) {
        if (!(ss.setting == r.setting)) continue;
        if (ss.area) area = adaptive ? ss.area->adaptive_mm2 : ss.area->non_adaptive_mm2;
        tol = adaptive ? ss.adaptive_tolerated : ss.non_adaptive_tolerated;
        if (ss.quality) quality = adaptive ? &ss.quality->adaptive : &ss.quality->non_adaptive;
      }
      const double rate = success_rate(r.tally);
      out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{:.6f},{:.6f},{},{},{},{},{},{}\n",
                         csv_field(s.progress.campaign.name), s.progress.campaign.revision,
                         csv_field(r.setting.object), r.setting.form, r.setting.approach,
                         r.tally.strategy, r.tally.successes, r.tally.attempts(), r.tally.errors,
                         r.tally.planned, std::isfinite(rate) ? fmt::format("{:.6f}", rate) : "",
                         r.ci.lower, r.ci.upper, num(area), tol ? num(tol->plus_x) : "",
                         tol ? num(tol->minus_x) : "", tol ? num(tol->plus_y) : "",
                         tol ? num(tol->minus_y) : "", csv_field(r.setting.params));
      out.pop_back();  // the line goes on with the quality and the engine
      out += fmt::format("{},{},setting,{}\n", quality_csv(quality), r.setting.engine,
                         engine_counts_csv(nullptr));
    }
    if (s.engines) out += engines_csv(s.progress.campaign, *s.engines);
  }
  return out;
}

}  // namespace graspctl
