#include "trials/quality_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "protocol/disturbance.hpp"
#include "trials/statistics.hpp"

namespace graspctl {
namespace {

// one strategy's records of the setting, summarised
StrategyQuality strategy_quality(const std::vector<const QualityRecord*>& records) {
  StrategyQuality s;
  std::vector<double> epsilon;
  std::array<std::vector<double>, 6> pulls;
  for (const QualityRecord* r : records) {
    if (!r->disturbance.empty()) s.disturbance = r->disturbance;
    if (!r->success) continue;
    epsilon.push_back(r->grasp_epsilon);
    if (r->disturbance_passed) {
      ++s.tested;
      s.passed += *r->disturbance_passed ? 1 : 0;
    }
    for (std::size_t k = 0; k < pulls.size(); ++k)
      pulls[k].push_back(r->pull_held_n[k]);
  }
  s.epsilon = quartiles(std::move(epsilon));
  for (std::size_t k = 0; k < pulls.size(); ++k)
    s.pull_held_n[k] = quartiles(std::move(pulls[k]));
  return s;
}

// a pair's comparison added in
void compare(QualityComparison& c, const QualityRecord& a, const QualityRecord& n) {
  if (!a.success || !n.success) return;
  if (std::isfinite(a.grasp_epsilon) && std::isfinite(n.grasp_epsilon)) {
    ++c.pairs;
    if (a.grasp_epsilon > n.grasp_epsilon) ++c.adaptive_higher;
    if (n.grasp_epsilon > a.grasp_epsilon) ++c.non_adaptive_higher;
  }
  for (std::size_t k = 0; k < a.pull_held_n.size(); ++k) {
    const double fa = a.pull_held_n[k];
    const double fn = n.pull_held_n[k];
    if (!std::isfinite(fa) || !std::isfinite(fn)) continue;
    ++c.pull_pairs[k];
    c.pull_adaptive_higher[k] += fa > fn ? 1 : 0;
    c.pull_non_adaptive_higher[k] += fn > fa ? 1 : 0;
  }
  if (a.disturbance_passed && n.disturbance_passed) {
    ++c.tested;
    const bool pa = *a.disturbance_passed;
    const bool pn = *n.disturbance_passed;
    c.both_passed += pa && pn ? 1 : 0;
    c.adaptive_only += pa && !pn ? 1 : 0;
    c.non_adaptive_only += pn && !pa ? 1 : 0;
  }
}

std::string number(double v, const char* format) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : "-";
}

std::string quartiles_text(const Quartiles& q, const char* format) {
  if (q.n == 0) return "none held";
  return fmt::format("{} ({} to {}, n {})", number(q.median, format), number(q.q1, format),
                     number(q.q3, format), q.n);
}

std::string pass_text(const StrategyQuality& s) {
  return s.tested > 0
             ? fmt::format("{}/{} ({:.0f}%)", s.passed, s.tested, 100.0 * s.passed / s.tested)
             : "0/0";
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json quartiles_json(const Quartiles& q) {
  return {{"n", q.n},
          {"q1", finite_or_null(q.q1)},
          {"median", finite_or_null(q.median)},
          {"q3", finite_or_null(q.q3)}};
}

nlohmann::json strategy_json(const StrategyQuality& s) {
  nlohmann::json j = {{"epsilon", quartiles_json(s.epsilon)}};
  if (s.disturbance.empty()) return j;
  j["disturbance"] = {{"kind", s.disturbance}, {"tested", s.tested}, {"passed", s.passed}};
  if (s.disturbance == "pull6")
    for (std::size_t k = 0; k < s.pull_held_n.size(); ++k)
      j["disturbance"]["pull_held_n"][kPullDirections[k]] = quartiles_json(s.pull_held_n[k]);
  return j;
}

}  // namespace

Quartiles quartiles(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  Quartiles q;
  q.n = static_cast<int>(values.size());
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  const auto at = [&](double p) {
    const double pos = p * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  q.q1 = at(0.25);
  q.median = at(0.5);
  q.q3 = at(0.75);
  return q;
}

double QualityComparison::sign_p() const {
  return mcnemar_exact_p(adaptive_higher, non_adaptive_higher);
}

double QualityComparison::mcnemar_p() const {
  return mcnemar_exact_p(adaptive_only, non_adaptive_only);
}

double QualityComparison::pull_sign_p(std::size_t direction) const {
  return mcnemar_exact_p(pull_adaptive_higher.at(direction),
                         pull_non_adaptive_higher.at(direction));
}

bool SettingQuality::measured() const noexcept {
  for (const StrategyQuality* s : {&adaptive, &non_adaptive})
    if (s->epsilon.n > 0 || !s->disturbance.empty()) return true;
  return false;
}

SettingQuality setting_quality(const std::vector<QualityRecord>& records,
                               const GraspSetting& setting) {
  std::vector<const QualityRecord*> adaptive;
  std::vector<const QualityRecord*> non_adaptive;
  // the non-adaptive trial of each cell and repetition, to pair the adaptive ones with
  std::map<std::tuple<double, double, int>, const QualityRecord*> partner;
  for (const QualityRecord& r : records) {
    if (!(r.setting == setting)) continue;
    if (r.strategy == "adaptive") {
      adaptive.push_back(&r);
    } else {
      non_adaptive.push_back(&r);
      partner[{r.offset_x_mm, r.offset_y_mm, r.repetition}] = &r;
    }
  }
  SettingQuality q;
  q.adaptive = strategy_quality(adaptive);
  q.non_adaptive = strategy_quality(non_adaptive);
  for (const QualityRecord* a : adaptive)
    if (auto it = partner.find({a->offset_x_mm, a->offset_y_mm, a->repetition});
        it != partner.end())
      compare(q.paired, *a, *it->second);
  return q;
}

namespace {

// the epsilon's line and its paired comparison's
std::string epsilon_lines(const SettingQuality& q, const std::string& name) {
  if (q.adaptive.epsilon.n + q.non_adaptive.epsilon.n == 0) return "";
  std::string out = fmt::format(
      "  quality {} (epsilon of the grasps held, median (quartiles)): adaptive {}, "
      "non-adaptive {}\n",
      name, quartiles_text(q.adaptive.epsilon, "{:.4f}"),
      quartiles_text(q.non_adaptive.epsilon, "{:.4f}"));
  const QualityComparison& c = q.paired;
  return out + fmt::format(
                   "    paired, both held: adaptive higher in {}, non-adaptive in {} of {} pairs, "
                   "exact sign test p = {:.4g}\n",
                   c.adaptive_higher, c.non_adaptive_higher, c.pairs, c.sign_p());
}

// pull6's held forces: the medians per strategy, then the pairs direction by direction
std::string pull_lines(const SettingQuality& q) {
  std::string out;
  for (const auto& [who, s] :
       {std::pair{"adaptive", &q.adaptive}, std::pair{"non-adaptive", &q.non_adaptive}}) {
    std::string held;
    for (std::size_t k = 0; k < s->pull_held_n.size(); ++k)
      held += fmt::format("{} {} ", kPullDirections[k], number(s->pull_held_n[k].median, "{:.2f}"));
    out +=
        fmt::format("    held force, median [N], {}: {}\n", who, held.substr(0, held.size() - 1));
  }
  std::string paired;
  for (std::size_t k = 0; k < q.paired.pull_pairs.size(); ++k)
    paired += fmt::format("{}{} {}/{} of {} (p = {:.3g})", k == 0 ? "" : ", ", kPullDirections[k],
                          q.paired.pull_adaptive_higher[k], q.paired.pull_non_adaptive_higher[k],
                          q.paired.pull_pairs[k], q.paired.pull_sign_p(k));
  return out +
         "    held force, paired, both held: adaptive higher / lower, exact sign test: " + paired +
         "\n";
}

}  // namespace

std::string quality_text(const SettingQuality& q, const std::string& name) {
  if (!q.measured()) return "";
  std::string out = epsilon_lines(q, name);
  const std::string& kind =
      q.adaptive.disturbance.empty() ? q.non_adaptive.disturbance : q.adaptive.disturbance;
  if (kind.empty()) return out;
  out += fmt::format("  disturbance {} {}: passed adaptive {}, non-adaptive {}", name, kind,
                     pass_text(q.adaptive), pass_text(q.non_adaptive));
  out += fmt::format(
      "; paired, both held: {} of {} both passed, {} only adaptive, {} only "
      "non-adaptive, exact McNemar p = {:.4g}\n",
      q.paired.both_passed, q.paired.tested, q.paired.adaptive_only, q.paired.non_adaptive_only,
      q.paired.mcnemar_p());
  return kind == "pull6" ? out + pull_lines(q) : out;
}

nlohmann::json quality_json(const SettingQuality& q) {
  const QualityComparison& c = q.paired;
  nlohmann::json pulls = nlohmann::json::object();
  for (std::size_t k = 0; k < c.pull_pairs.size(); ++k)
    if (c.pull_pairs[k] > 0)
      pulls[kPullDirections[k]] = {{"pairs", c.pull_pairs[k]},
                                   {"adaptive_higher", c.pull_adaptive_higher[k]},
                                   {"non_adaptive_higher", c.pull_non_adaptive_higher[k]},
                                   {"sign_p", c.pull_sign_p(k)}};
  return {{"adaptive", strategy_json(q.adaptive)},
          {"non_adaptive", strategy_json(q.non_adaptive)},
          {"paired",
           {{"pairs", c.pairs},
            {"adaptive_higher", c.adaptive_higher},
            {"non_adaptive_higher", c.non_adaptive_higher},
            {"sign_p", c.sign_p()},
            {"disturbance_pairs", c.tested},
            {"both_passed", c.both_passed},
            {"adaptive_only_passed", c.adaptive_only},
            {"non_adaptive_only_passed", c.non_adaptive_only},
            {"disturbance_mcnemar_p", c.mcnemar_p()},
            {"pull_held_n", pulls}}}};
}

}  // namespace graspctl
