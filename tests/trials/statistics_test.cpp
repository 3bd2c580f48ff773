// The statistics of the summaries against values computed independently: published Wilson
// intervals, the exact McNemar test from binomial sums, and areas and tolerated offsets on a small
// grid whose outcomes the test chooses.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "controller/errors.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/fixtures.hpp"
#include "trials/campaign.hpp"
#include "trials/statistics.hpp"

namespace graspctl {
namespace {

TEST(Wilson, MatchesPublishedValues) {
  // Newcombe (1998), Statistics in Medicine 17:857-872, Table I, method 3 (score, no correction)
  struct Case {
    int k, n;
    double lo, hi;
  };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605},
                        Case{0, 20, 0.0, 0.1611}, Case{1, 29, 0.0061, 0.1718}}) {
    const Interval i = wilson_interval(c.k, c.n);
    EXPECT_NEAR(i.lower, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(i.upper, c.hi, 5e-5) << c.k << "/" << c.n;
  }
}

TEST(Wilson, PropertiesOnRandomCases) {
  std::mt19937 rng(5);
  for (int i = 0; i < 2000; ++i) {
    const int n = 1 + static_cast<int>(rng() % 500);
    const int k = static_cast<int>(rng() % (n + 1));
    const Interval w = wilson_interval(k, n);
    const double p = static_cast<double>(k) / n;
    EXPECT_LE(0.0, w.lower);
    EXPECT_LE(w.lower, p + 1e-12);
    EXPECT_LE(p - 1e-12, w.upper);
    EXPECT_LE(w.upper, 1.0);
    // symmetric in successes and failures
    const Interval m = wilson_interval(n - k, n);
    EXPECT_NEAR(w.lower, 1.0 - m.upper, 1e-12);
    // four times the data, a narrower interval
    const Interval more = wilson_interval(4 * k, 4 * n);
    EXPECT_LT(more.upper - more.lower, w.upper - w.lower);
  }
  EXPECT_THROW(wilson_interval(5, 4), ConfigError);
  EXPECT_THROW(wilson_interval(-1, 4), ConfigError);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).upper, 1.0);
}

// sum_{i <= k} C(n, i) / 2^n by exact integer binomials (n <= 60)
double binomial_tail(int n, int k) {
  long double sum = 0;
  unsigned long long c = 1;
  for (int i = 0; i <= k; ++i) {
    sum += c;
    c = c * static_cast<unsigned long long>(n - i) / static_cast<unsigned long long>(i + 1);
  }
  return static_cast<double>(sum / std::pow(2.0L, n));
}

TEST(McNemar, ExactPValues) {
  EXPECT_NEAR(mcnemar_exact_p(1, 9), 22.0 / 1024.0, 1e-15);
  EXPECT_NEAR(mcnemar_exact_p(0, 5), 2.0 / 32.0, 1e-15);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(3, 3), 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(2, 7), mcnemar_exact_p(7, 2));
  std::mt19937 rng(11);
  for (int i = 0; i < 500; ++i) {
    const int b = static_cast<int>(rng() % 30);
    const int c = static_cast<int>(rng() % 30);
    if (b + c == 0) continue;
    const double expect = std::min(1.0, 2.0 * binomial_tail(b + c, std::min(b, c)));
    EXPECT_NEAR(mcnemar_exact_p(b, c), expect, 1e-12 * std::max(1.0, expect)) << b << "," << c;
  }
  // large counts neither overflow nor give NaN
  const double p = mcnemar_exact_p(10, 400);  // about 1e-104
  EXPECT_TRUE(std::isfinite(p));
  EXPECT_GT(p, 0.0);
  EXPECT_LT(p, 1e-90);
  EXPECT_THROW(mcnemar_exact_p(-1, 2), ConfigError);
}

// the known grid: x in {-10..10}, y in {-5, 0, 5}, step 5 mm, two repetitions
bool adaptive_succeeds(double x, double y, int rep) {
  if (x == 5 && y == 5) return rep == 0;  // exactly 50%: still covered
  return x != 10;
}
bool non_adaptive_succeeds(double x, double y, int rep) {
  if (x == 0 && y == 5) return rep == 0;
  return y == 0 && (x == 0 || x == -5);
}

class KnownGrid : public ::testing::Test {
 protected:
  void SetUp() override {
    test::CampaignFile file;
    file.name = "known";
    file.repetitions = 2;
    file.x_mm = {-10.0, 10.0};
    file.y_mm = {-5.0, 5.0};
    file.step_mm = 5.0;
    const Campaign c = Campaign::from_toml(file.toml(), "known.toml");
    info_ = store_.create_campaign(c.info(1), c.expand());
    for (const PlannedTrial& t : store_.planned_trials(info_.id, true)) {
      const bool ok = t.strategy == "adaptive"
                          ? adaptive_succeeds(t.offset_x_mm, t.offset_y_mm, t.repetition)
                          : non_adaptive_succeeds(t.offset_x_mm, t.offset_y_mm, t.repetition);
      StoredResult r;
      r.outcome = ok ? "success" : "failure";
      if (!ok) r.failure_reason = "missed";
      store_.store_result(t.id, r);
      // the expected pair counts, straight from the rules
      if (t.strategy == "adaptive") {
        const bool other = non_adaptive_succeeds(t.offset_x_mm, t.offset_y_mm, t.repetition);
        b_ += ok && !other;
        c_ += !ok && other;
        successes_ += ok;
      }
    }
  }
  Database db_ = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store_{db_};
  CampaignInfo info_;
  int b_ = 0, c_ = 0, successes_ = 0;
};

TEST_F(KnownGrid, AreasRatioAndIncrease) {
  const CampaignSummary s = summarize(store_, info_);
  ASSERT_EQ(s.settings.size(), 1u);
  ASSERT_TRUE(s.settings[0].area);
  const AreaComparison& a = *s.settings[0].area;
  EXPECT_DOUBLE_EQ(a.adaptive_mm2, 12 * 25.0);     // every column but x = 10
  EXPECT_DOUBLE_EQ(a.non_adaptive_mm2, 3 * 25.0);  // (0,0), (-5,0), (0,5)
  EXPECT_DOUBLE_EQ(*a.ratio(), 4.0);
  EXPECT_DOUBLE_EQ(*a.increase_percent(), 300.0);
}

TEST_F(KnownGrid, ToleratedOffsets) {
  const CampaignSummary s = summarize(store_, info_);
  const ToleratedOffsets& ad = *s.settings[0].adaptive_tolerated;
  EXPECT_EQ(ad.plus_x, 5.0);
  EXPECT_EQ(ad.minus_x, 10.0);
  EXPECT_EQ(ad.plus_y, 5.0);
  EXPECT_EQ(ad.minus_y, 5.0);
  const ToleratedOffsets& na = *s.settings[0].non_adaptive_tolerated;
  EXPECT_EQ(na.plus_x, 0.0);
  EXPECT_EQ(na.minus_x, 5.0);
  EXPECT_EQ(na.plus_y, 5.0);
  EXPECT_EQ(na.minus_y, 0.0);
}

TEST_F(KnownGrid, RatesIntervalsAndPairedTest) {
  const CampaignSummary s = summarize(store_, info_);
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.adaptive.successes, successes_);
  EXPECT_EQ(s.adaptive.attempts(), 30);
  EXPECT_EQ(s.non_adaptive.successes, 2 * 2 + 1);
  EXPECT_EQ(s.paired.pairs(), 30);
  EXPECT_EQ(s.paired.adaptive_only, b_);
  EXPECT_EQ(s.paired.non_adaptive_only, c_);
  EXPECT_NEAR(s.paired.p_value(), std::min(1.0, 2.0 * binomial_tail(b_ + c_, std::min(b_, c_))),
              1e-12);
  // Wilson from the textbook formula, computed here
  const double n = 30, p = successes_ / n, z = 1.959963984540054;
  const double lo = (p + z * z / (2 * n) - z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n))) /
                    (1 + z * z / n);
  EXPECT_NEAR(s.adaptive_ci.lower, lo, 1e-12);
  const std::string sentence = paired_sentence(s);
  EXPECT_NE(sentence.find(fmt::format("adaptive {}/30", successes_)), std::string::npos)
      << sentence;
  EXPECT_NE(sentence.find("versus non-adaptive 5/30 (16.7%"), std::string::npos) << sentence;
  EXPECT_NE(sentence.find("exact McNemar p = "), std::string::npos) << sentence;
}

TEST_F(KnownGrid, TextJsonAndCsvAgree) {
  const std::vector<CampaignSummary> all{summarize(store_, info_)};
  const std::string text = summary_text(all);
  EXPECT_NE(text.find("adaptive 300 mm^2, non-adaptive 75 mm^2, ratio 4.00 (+300%)"),
            std::string::npos)
      << text;
  const auto j = nlohmann::json::parse(summary_json(all));
  EXPECT_EQ(j[0]["settings"][0]["area"]["ratio"], 4.0);
  EXPECT_EQ(j[0]["settings"][0]["tolerated_adaptive"]["minus_x_mm"], 10.0);
  EXPECT_EQ(j[0]["paired"]["adaptive_only"], b_);
  const std::string csv = summary_csv(all);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("known,1,glue_stick,2,top,non_adaptive,5,30,0,30,"), std::string::npos) << csv;
  // one engine: nothing of a cross-check, and the settings' text as it always was
  EXPECT_FALSE(all[0].engines);
  EXPECT_EQ(text.find("engine"), std::string::npos) << text;
  EXPECT_NE(text.find("  tolerated glue_stick, 2 fingers, top adaptive [mm]: "), std::string::npos)
      << text;
  EXPECT_TRUE(j[0]["engines"].is_null());
  EXPECT_EQ(j[0]["rows"][0]["engine"], "ode");
  EXPECT_NE(csv.find(",ode,setting,,,,,,,,\n"), std::string::npos) << csv;
}

// A campaign run on both engines, built here from an ODE plan and its copy on MuJoCo with the same
// seeds, x in {0, 5, 10} mm, two repetitions, outcomes the test chooses:
//   ODE succeeds except at x = 10 (and the adaptive trial at x = 10, repetition 1, is an error);
//   MuJoCo's adaptive grasp as ODE's, but fails at x = 5 in repetition 1; its non-adaptive one
//   succeeds at x = 0 and at x = 10 in repetition 0 only.
// Adaptive: a = 3, b = 1, c = 0, d = 1; non-adaptive: a = 2, b = 2, c = 1, d = 1; over both:
// a = 5, b = 3, c = 1, d = 2, n = 11: po = 7/11, pe = (8 * 6 + 3 * 5) / 121 = 63/121,
// kappa = (77 - 63) / (121 - 63) = 14/58; McNemar of 3 and 1: 2 (1 + 4) / 16 = 0.625.
class TwoEngines : public ::testing::Test {
 protected:
  void SetUp() override {
    test::CampaignFile file;
    file.name = "twin";
    file.repetitions = 2;
    file.x_mm = {0.0, 10.0};
    file.step_mm = 5.0;
    const Campaign c = Campaign::from_toml(file.toml(), "twin.toml");
    std::vector<PlannedTrial> trials = c.expand();
    const std::size_t n = trials.size();
    for (std::size_t i = 0; i < n; ++i) {
      PlannedTrial t = trials[i];
      t.engine = "mujoco";
      t.position = static_cast<int>(n + i);
      trials.push_back(t);
    }
    info_ = store_.create_campaign(c.info(1), trials);
    for (const PlannedTrial& t : store_.planned_trials(info_.id, true)) {
      const bool adaptive = t.strategy == "adaptive";
      const double x = t.offset_x_mm;
      const bool ok = t.engine == "ode" ? x != 10
                                        : (adaptive ? x != 10 && !(x == 5 && t.repetition == 1)
                                                    : x == 0 || (x == 10 && t.repetition == 0));
      StoredResult r;
      r.outcome = ok ? "success" : "failure";
      if (!ok) r.failure_reason = t.engine == "ode" ? "slipped" : "no_contact";
      if (t.engine == "ode" && adaptive && x == 10 && t.repetition == 1) {
        r.outcome = "error";
        r.failure_reason = "blow_up";
      }
      store_.store_result(t.id, r);
    }
  }
  Database db_ = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store_{db_};
  CampaignInfo info_;
};

TEST_F(TwoEngines, SummaryCrossChecksTheEngines) {
  const CampaignSummary s = summarize(store_, info_);
  ASSERT_TRUE(s.engines);
  const EngineAgreement& e = *s.engines;
  EXPECT_EQ(e.error_pairs, 1);
  EXPECT_EQ(e.overall.pairs(), 11);
  EXPECT_EQ(e.overall.both, 5);
  EXPECT_EQ(e.overall.ode_only, 3);
  EXPECT_EQ(e.overall.mujoco_only, 1);
  EXPECT_EQ(e.overall.neither, 2);
  EXPECT_NEAR(cohen_kappa(e.overall), 14.0 / 58.0, 1e-15);
  EXPECT_DOUBLE_EQ(engine_mcnemar_p(e.overall), 0.625);
  ASSERT_EQ(e.settings.size(), 1u);
  ASSERT_EQ(e.settings[0].strategies.size(), 2u);
  EXPECT_EQ(e.settings[0].strategies[0].first, "adaptive");
  EXPECT_NEAR(cohen_kappa(e.settings[0].strategies[0].second), 6.0 / 11.0, 1e-15);
  EXPECT_EQ(cohen_kappa(e.settings[0].strategies[1].second), 0.0);
  ASSERT_EQ(e.disagreements.size(), 4u);
  // plan order: repetition 0 at x = 5 and 10 (non-adaptive), then repetition 1 at x = 5
  EXPECT_EQ(e.disagreements[0].offset_x_mm, 5.0);
  EXPECT_EQ(e.disagreements[1].offset_x_mm, 10.0);
  EXPECT_TRUE(e.disagreements[1].mujoco_success);
  EXPECT_EQ(e.disagreements[1].ode_reason, "slipped");
  EXPECT_EQ(e.disagreements[2].strategy, "adaptive");
  // each engine's trials are settings of their own
  EXPECT_EQ(s.settings.size(), 2u);
  EXPECT_EQ(s.rows.size(), 4u);
  // the strategies compared per engine, the overall on the first engine alone: no seed twice
  EXPECT_EQ(s.engine, "ode");
  EXPECT_EQ(s.adaptive.planned, 6);
  EXPECT_EQ(s.adaptive.successes, 4);
  EXPECT_EQ(s.paired.pairs(), 5);  // the error pair left out
  ASSERT_EQ(s.values.size(), 2u);
  EXPECT_EQ(s.values[0].engine, "ode");
  EXPECT_EQ(s.values[1].engine, "mujoco");
  EXPECT_EQ(s.values[1].adaptive.planned, 6);
  EXPECT_EQ(s.values[1].adaptive.successes, 3);
  EXPECT_EQ(value_label(s.values[1]), "on mujoco");
  const std::string text = summary_text({s});
  EXPECT_NE(text.find("  per engine, over every grasp:\n    on ode: adaptive 4/5"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n    on mujoco: adaptive 3/"), std::string::npos) << text;
  // said once per engine, never again pooled or repeated
  EXPECT_EQ(text.find("\n  adaptive "), std::string::npos) << text;
  EXPECT_EQ(text.find("on ode: adaptive"), text.rfind("on ode: adaptive")) << text;
}

TEST_F(TwoEngines, TextJsonAndCsvSayTheCrossCheck) {
  const std::vector<CampaignSummary> all{summarize(store_, info_)};
  const std::string text = summary_text(all);
  EXPECT_NE(text.find("  engines: ode vs mujoco on 11 pairs: agree 7 (63.6%), kappa 0.24, only "
                      "ode 3, only mujoco 1, exact McNemar p = 0.6250\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines glue_stick, 2 fingers, top: 11 pairs: agree 7 (63.6%)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines glue_stick, 2 fingers, top adaptive: 5 pairs: agree 4 (80.0%), "
                      "kappa 0.55, only ode 1, only mujoco 0, exact McNemar p = 1.0000\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines glue_stick, 2 fingers, top non-adaptive: 6 pairs: agree 3 "
                      "(50.0%), kappa 0.00, only ode 2, only mujoco 1"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines: 1 pair left out, an error on either side\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines disagree on 4 pairs:\n    glue_stick, 2 fingers, top, "
                      "non-adaptive, offset (5, 0) mm, repetition 0, seed "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(": ode failure: slipped (trial "), std::string::npos) << text;
  EXPECT_NE(text.find("mujoco failure: no_contact (trial "), std::string::npos) << text;
  // the settings of each engine are told apart: the table's engine column and " on mujoco"
  EXPECT_NE(text.find("errors  engine\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  tolerated glue_stick, 2 fingers, top adaptive [mm]: "), std::string::npos)
      << text;
  EXPECT_NE(text.find("  tolerated glue_stick, 2 fingers, top on mujoco adaptive [mm]: "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  area glue_stick, 2 fingers, top on mujoco: "), std::string::npos) << text;

  const auto j = nlohmann::json::parse(summary_json(all))[0];
  ASSERT_TRUE(j["engines"].is_object());
  EXPECT_EQ(j["engines"]["pairs"], 11);
  EXPECT_EQ(j["engines"]["ode_only"], 3);
  EXPECT_EQ(j["engines"]["error_pairs"], 1);
  EXPECT_NEAR(j["engines"]["kappa"].get<double>(), 14.0 / 58.0, 1e-15);
  EXPECT_DOUBLE_EQ(j["engines"]["mcnemar_p"].get<double>(), 0.625);
  EXPECT_EQ(j["engines"]["disagreements"].size(), 4u);
  EXPECT_EQ(j["engines"]["settings"][0]["strategies"][1]["strategy"], "non_adaptive");
  int mujoco_rows = 0;
  for (const auto& row : j["rows"])
    mujoco_rows += row["engine"] == "mujoco";
  EXPECT_EQ(mujoco_rows, 2);
  EXPECT_EQ(j["settings"][1]["engine"], "mujoco");

  const std::string csv = summary_csv(all);
  // the header, 4 rows of the settings' strategies, then the cross-check's: the whole campaign,
  // the setting, its 2 strategies; every row with the header's number of fields
  std::vector<std::string> lines;
  for (std::size_t at = 0, end; (end = csv.find('\n', at)) != std::string::npos; at = end + 1)
    lines.push_back(csv.substr(at, end - at));
  ASSERT_EQ(lines.size(), 9u) << csv;
  for (const std::string& line : lines)
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 35) << line;
  EXPECT_EQ(lines[5],
            "twin,1,,,,,,,1,,,,,,,,,,,,,,,,,,,engines,11,5,3,1,2,0.636364,0.241379,0.625");
  EXPECT_EQ(lines[7].substr(0, 32), "twin,1,glue_stick,2,top,adaptive");
  EXPECT_NE(lines[7].find(",{},,,,,,,,,engines,5,3,1,0,1,0.800000,0.545455,1"), std::string::npos)
      << lines[7];
  EXPECT_NE(csv.find(",mujoco,setting,,,,,,,,\n"), std::string::npos) << csv;
}

// A sweep of two values over two grasps with chosen outcomes: each value is a setting of its own
// per grasp, with its own pairs, areas and rows, and per value over both grasps the rates and
// the exact McNemar test, in text, JSON and CSV.
TEST(SweptSummary, EveryValueIsSummarisedWithItsOwnPairedTest) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  test::CampaignFile file;
  file.name = "swept";
  file.objects = {"glue_stick", "mug"};
  file.repetitions = 3;
  file.x_mm = {0.0, 10.0};
  file.tables = "[sweep]\ncontroller.closing_speed = [0.05, 0.08]\n";
  const Campaign c = Campaign::from_toml(file.toml(), "swept.toml");
  const CampaignInfo info = store.create_campaign(c.info(1), c.expand());
  // at 0.05 both strategies succeed everywhere; at 0.08 the non-adaptive one fails at x = 10 mm
  for (const PlannedTrial& t : store.planned_trials(info.id, true)) {
    const bool fast = decode_params(t.params).at(0).second == 0.08;
    StoredResult r;
    r.outcome = fast && t.strategy == "non_adaptive" && t.offset_x_mm > 0 ? "failure" : "success";
    store.store_result(t.id, r);
  }
  const CampaignSummary s = summarize(store, info);
  ASSERT_EQ(s.settings.size(), 4u);  // 2 grasps x 2 values
  ASSERT_EQ(s.rows.size(), 8u);
  ASSERT_EQ(s.values.size(), 2u);
  const std::string slow = R"({"controller.closing_speed":0.05})";
  const std::string fast = R"({"controller.closing_speed":0.08})";
  EXPECT_EQ(s.values[0].params, slow);
  EXPECT_EQ(s.values[1].params, fast);
  // per value over both grasps: 2 grasps x 2 offsets x 3 repetitions = 12 pairs
  EXPECT_EQ(s.values[0].paired.pairs(), 12);
  EXPECT_EQ(s.values[0].paired.adaptive_only, 0);
  EXPECT_EQ(s.values[0].paired.p_value(), 1.0);
  EXPECT_EQ(s.values[1].paired.pairs(), 12);
  EXPECT_EQ(s.values[1].paired.adaptive_only, 6);
  EXPECT_NEAR(s.values[1].paired.p_value(), 2.0 / 64.0, 1e-15);
  EXPECT_EQ(s.values[1].non_adaptive.successes, 6);
  EXPECT_EQ(s.values[1].adaptive.successes, 12);
  // per setting: the mug at 0.08 has its 3 discordant pairs
  const SettingSummary& mug_fast = s.settings[3];
  EXPECT_EQ(mug_fast.setting, (GraspSetting{"mug", 2, "top", fast}));
  EXPECT_EQ(mug_fast.paired.adaptive_only, 3);
  ASSERT_TRUE(mug_fast.area);
  EXPECT_DOUBLE_EQ(mug_fast.area->adaptive_mm2, 200.0);
  EXPECT_DOUBLE_EQ(mug_fast.area->non_adaptive_mm2, 100.0);
  // over everything
  EXPECT_EQ(s.paired.pairs(), 24);
  EXPECT_EQ(s.paired.adaptive_only, 6);

  const std::vector<CampaignSummary> all{s};
  const std::string text = summary_text(all);
  EXPECT_NE(text.find("swept values"), std::string::npos) << text;
  EXPECT_NE(text.find("area mug, 2 fingers, top, controller.closing_speed=0.08: adaptive 200 mm^2"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("    controller.closing_speed=0.08: adaptive 12/12 (100.0%"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("exact McNemar p = 0.031"), std::string::npos) << text;
  EXPECT_NE(text.find("(12 pairs, 6 only adaptive, 0 only non-adaptive)"), std::string::npos)
      << text;
  const auto j = nlohmann::json::parse(summary_json(all))[0];
  ASSERT_EQ(j["sweep"].size(), 2u);
  EXPECT_EQ(j["sweep"][1]["params"]["controller.closing_speed"], 0.08);
  EXPECT_EQ(j["sweep"][1]["label"], "controller.closing_speed=0.08");
  EXPECT_EQ(j["sweep"][1]["paired"]["adaptive_only"], 6);
  EXPECT_NEAR(j["sweep"][1]["paired"]["mcnemar_p"].get<double>(), 2.0 / 64.0, 1e-15);
  EXPECT_EQ(j["sweep"][0]["non_adaptive"]["successes"], 12);
  EXPECT_EQ(j["settings"][3]["params"]["controller.closing_speed"], 0.08);
  EXPECT_EQ(j["rows"][0]["params"]["controller.closing_speed"], 0.05);
  const std::string csv = summary_csv(all);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_NE(csv.find(R"(swept,1,mug,2,top,non_adaptive,3,6,0,6,0.500000,)"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find(R"(,"{""controller.closing_speed"":0.08}")"), std::string::npos) << csv;

  // a campaign without a sweep has no per-value summary, and its text says nothing of one
  Database plain_db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore plain(plain_db);
  const Campaign p = Campaign::from_toml(
      "name = \"plain\"\nobjects = [\"mug\"]\nforms = [2]\napproaches = [\"top\"]\n[grid]\n"
      "x_mm = [0, 0]\ny_mm = [0, 0]\nstep_mm = 5\n",
      "plain.toml");
  const CampaignSummary ps = summarize(plain, plain.create_campaign(p.info(1), p.expand()));
  EXPECT_TRUE(ps.values.empty());
  EXPECT_EQ(summary_text({ps}).find("swept"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(summary_json({ps}))[0]["sweep"].empty());
}

}  // namespace
}  // namespace graspctl
