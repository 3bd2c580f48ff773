// The engines' cross-check against values computed by hand: Cohen's kappa of known tables, its
// properties on many seeded random tables, the tallies per setting and strategy of known pairs,
// and the text and JSON the summary shows of them.
#include "trials/engine_agreement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "trials/statistics.hpp"

namespace graspctl {
namespace {

EngineCounts table(int a, int b, int c, int d) {
  EngineCounts t;
  t.both = a;
  t.ode_only = b;
  t.mujoco_only = c;
  t.neither = d;
  return t;
}

// kappa straight from its definition, in doubles
double kappa_by_hand(int a, int b, int c, int d) {
  const double n = a + b + c + d;
  const double po = (a + d) / n;
  const double p1 = (a + b) / n;
  const double p2 = (a + c) / n;
  const double pe = p1 * p2 + (1 - p1) * (1 - p2);
  return (po - pe) / (1 - pe);
}

TEST(EngineAgreement, KappaOfKnownTables) {
  // po = 35/50 = 0.7; p_ode = 25/50, p_mujoco = 30/50: pe = 0.5 * 0.6 + 0.5 * 0.4 = 0.5
  const EngineCounts t = table(20, 5, 10, 15);
  EXPECT_DOUBLE_EQ(agreement_rate(t), 0.7);
  EXPECT_NEAR(cohen_kappa(t), 0.4, 1e-15);
  EXPECT_NEAR(engine_mcnemar_p(t), mcnemar_exact_p(5, 10), 1e-15);
  // po = 0.9, pe = 0.9 * 0.9 + 0.1 * 0.1 = 0.82: kappa = 0.08 / 0.18
  EXPECT_NEAR(cohen_kappa(table(85, 5, 5, 5)), 0.08 / 0.18, 1e-15);
  // agreement no better than chance: kappa 0 (p_ode = 1, p_mujoco = 1/2, pe = po = 1/2)
  EXPECT_NEAR(cohen_kappa(table(10, 10, 0, 0)), 0.0, 1e-15);
  // always opposite, half each: kappa -1
  EXPECT_NEAR(cohen_kappa(table(0, 7, 7, 0)), -1.0, 1e-15);
  // perfect agreement with both outcomes seen: exactly 1
  EXPECT_EQ(cohen_kappa(table(3, 0, 0, 9)), 1.0);
}

TEST(EngineAgreement, KappaIsUndefinedWhereChanceAgreesAlways) {
  EXPECT_TRUE(std::isnan(cohen_kappa(table(12, 0, 0, 0))));
  EXPECT_EQ(kappa_undefined_reason(table(12, 0, 0, 0)), "both engines always succeed");
  EXPECT_TRUE(std::isnan(cohen_kappa(table(0, 0, 0, 4))));
  EXPECT_EQ(kappa_undefined_reason(table(0, 0, 0, 4)), "both engines always fail");
  EXPECT_TRUE(std::isnan(cohen_kappa(EngineCounts{})));
  EXPECT_TRUE(std::isnan(agreement_rate(EngineCounts{})));
  EXPECT_EQ(kappa_undefined_reason(EngineCounts{}), "no pairs");
  EXPECT_EQ(kappa_undefined_reason(table(20, 5, 10, 15)), "");
  // each engine constant but on opposite outcomes: pe = 0, kappa 0
  EXPECT_EQ(cohen_kappa(table(0, 6, 0, 0)), 0.0);
  EXPECT_EQ(kappa_undefined_reason(table(0, 6, 0, 0)), "");
  // the text says why rather than printing nan
  const std::string text = engine_counts_text(table(12, 0, 0, 0));
  EXPECT_EQ(text,
            "agree 12 (100.0%), kappa undefined (both engines always succeed), only ode 0, only "
            "mujoco 0, exact McNemar p = 1.0000");
}

TEST(EngineAgreement, PropertiesOnRandomTables) {
  std::mt19937 rng(20240611);
  for (int i = 0; i < 20000; ++i) {
    // small counts make the corner cases (zeros, constant engines) common
    const int range = i % 3 == 0 ? 4 : 60;
    std::uniform_int_distribution<int> count(0, range);
    const int a = count(rng), b = count(rng), c = count(rng), d = count(rng);
    if (a + b + c + d == 0) continue;
    const EngineCounts t = table(a, b, c, d);
    const double kappa = cohen_kappa(t);
    const double agree = agreement_rate(t);
    EXPECT_GE(agree, 0.0);
    EXPECT_LE(agree, 1.0);
    EXPECT_DOUBLE_EQ(agree, static_cast<double>(a + d) / (a + b + c + d));
    // pe = 1 exactly when both engines are constant on the same outcome
    const bool constant = (b + c == 0) && (a == 0 || d == 0);
    EXPECT_EQ(std::isnan(kappa), constant) << a << " " << b << " " << c << " " << d;
    // swapping the engines changes nothing
    const EngineCounts swapped = table(a, c, b, d);
    if (constant) {
      EXPECT_TRUE(std::isnan(cohen_kappa(swapped)));
      continue;
    }
    EXPECT_EQ(kappa, cohen_kappa(swapped));
    EXPECT_EQ(engine_mcnemar_p(t), engine_mcnemar_p(swapped));
    EXPECT_LE(kappa, 1.0);
    EXPECT_GE(kappa, -1.0);
    EXPECT_EQ(kappa == 1.0, b == 0 && c == 0) << a << " " << b << " " << c << " " << d;
    EXPECT_NEAR(kappa, kappa_by_hand(a, b, c, d), 1e-12);
  }
}

EnginePair pair(std::string object, std::string strategy, double x, bool ode, bool mujoco) {
  EnginePair p;
  p.setting = {std::move(object), 2, "top"};
  p.strategy = std::move(strategy);
  p.offset_x_mm = x;
  p.seed = static_cast<std::int64_t>(x) + 100;
  p.ode_success = ode;
  p.mujoco_success = mujoco;
  if (!ode) p.ode_reason = "slipped";
  if (!mujoco) p.mujoco_reason = "no_contact";
  return p;
}

TEST(EngineAgreement, TalliesPerSettingAndStrategy) {
  const std::vector<EnginePair> pairs{
      pair("mug", "adaptive", 0, true, true),        pair("mug", "non_adaptive", 0, true, false),
      pair("mug", "adaptive", 5, false, true),       pair("mug", "non_adaptive", 5, false, false),
      pair("glue_stick", "adaptive", 0, true, true), pair("glue_stick", "adaptive", 5, true, true),
  };
  const EngineAgreement a = engine_agreement(pairs, 3);
  EXPECT_EQ(a.error_pairs, 3);
  EXPECT_EQ(a.overall.pairs(), 6);
  EXPECT_EQ(a.overall.both, 3);
  EXPECT_EQ(a.overall.ode_only, 1);
  EXPECT_EQ(a.overall.mujoco_only, 1);
  EXPECT_EQ(a.overall.neither, 1);
  ASSERT_EQ(a.settings.size(), 2u);
  EXPECT_EQ(a.settings[0].setting.object, "mug");  // plan order
  EXPECT_EQ(a.settings[0].pooled.pairs(), 4);
  ASSERT_EQ(a.settings[0].strategies.size(), 2u);
  EXPECT_EQ(a.settings[0].strategies[0].first, "adaptive");
  EXPECT_EQ(a.settings[0].strategies[0].second.mujoco_only, 1);
  EXPECT_EQ(a.settings[0].strategies[1].second.ode_only, 1);
  EXPECT_EQ(a.settings[0].strategies[1].second.neither, 1);
  EXPECT_EQ(a.settings[1].pooled.both, 2);
  EXPECT_EQ(a.settings[1].strategies.size(), 1u);
  ASSERT_EQ(a.disagreements.size(), 2u);
  EXPECT_EQ(a.disagreements[0].strategy, "non_adaptive");
  EXPECT_EQ(a.disagreements[1].offset_x_mm, 5.0);
}

TEST(EngineAgreement, CellsOfOneSettingAndStrategy) {
  std::vector<EnginePair> pairs{
      pair("mug", "adaptive", 0, true, true),       pair("mug", "adaptive", 5, true, false),
      pair("mug", "non_adaptive", 5, false, false), pair("glue_stick", "adaptive", 5, false, true),
      pair("mug", "adaptive", 5, false, true),      pair("mug", "adaptive", 0, true, true),
  };
  pairs[5].repetition = 1;
  pairs[4].repetition = 1;
  EngineCounts counts;
  const auto cells = engine_cells(pairs, {"mug", 2, "top"}, "adaptive", &counts);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0].offset_x_mm, 0.0);
  EXPECT_EQ(cells[0].pairs, 2);
  EXPECT_EQ(cells[0].ode_successes, 2);
  EXPECT_EQ(cells[0].mujoco_successes, 2);
  EXPECT_EQ(cells[1].offset_x_mm, 5.0);
  EXPECT_EQ(cells[1].pairs, 2);
  EXPECT_EQ(cells[1].ode_successes, 1);
  EXPECT_EQ(cells[1].mujoco_successes, 1);
  EXPECT_EQ(counts.pairs(), 4);
  EXPECT_EQ(counts.both, 2);
  EXPECT_EQ(counts.ode_only, 1);
  EXPECT_EQ(counts.mujoco_only, 1);
  EXPECT_TRUE(engine_cells(pairs, {"mug", 3, "top"}, "adaptive").empty());
  EXPECT_EQ(engine_cells(pairs, {"mug", 2, "top"}, "non_adaptive").size(), 1u);
}

TEST(EngineAgreement, TextListsTheDisagreementsUpToTheLimit) {
  std::vector<EnginePair> pairs;
  for (int i = 0; i < 5; ++i)
    pairs.push_back(pair("mug", "adaptive", i * 5.0, i % 2 == 0, true));
  pairs.push_back(pair("mug", "non_adaptive", 0, true, true));
  pairs[3].ode_trial_id = 7;
  pairs[3].mujoco_trial_id = 8;
  const EngineAgreement a = engine_agreement(pairs, 1);
  const std::string text = engine_agreement_text(a, 1);
  // 6 pairs: a = 4, b = 0, c = 2, d = 0: po = 4/6, p_ode = 4/6, p_mujoco = 1: pe = 4/6
  EXPECT_NE(text.find("  engines: ode vs mujoco on 6 pairs: agree 4 (66.7%), kappa 0.00, only ode "
                      "0, only mujoco 2, exact McNemar p = 0.5000\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines mug, 2 fingers, top: 6 pairs: agree 4"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines mug, 2 fingers, top adaptive: 5 pairs: agree 3 (60.0%)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines mug, 2 fingers, top non-adaptive: 1 pair: agree 1 (100.0%), "
                      "kappa undefined (both engines always succeed)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines: 1 pair left out, an error on either side\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  engines disagree on 2 pairs:\n    mug, 2 fingers, top, adaptive, offset "
                      "(5, 0) mm, repetition 0, seed 105: ode failure: slipped (trial 0), mujoco "
                      "success (trial 0)\n    ... and 1 more (graspctl summary --json lists them "
                      "all)\n"),
            std::string::npos)
      << text;
  // listed in full when the limit allows
  EXPECT_EQ(engine_agreement_text(a, 20).find("more"), std::string::npos);
  EXPECT_NE(engine_agreement_text(a, 20).find("seed 115: ode failure: slipped (trial 7)"),
            std::string::npos);
  // no pairs, only errors
  const std::string none = engine_agreement_text(engine_agreement({}, 2), 20);
  EXPECT_EQ(none,
            "  engines: ode vs mujoco: no pair of trials finished on both without an error\n"
            "  engines: 2 pairs left out, an error on either side\n");
}

TEST(EngineAgreement, JsonCarriesTheSameNumbers) {
  std::vector<EnginePair> pairs;
  for (int i = 0; i < 50; ++i) {
    // a = 20, b = 5, c = 10, d = 15
    const bool ode = i < 25;
    const bool mujoco = i < 20 || (i >= 25 && i < 35);
    pairs.push_back(pair("mug", i % 2 ? "adaptive" : "non_adaptive", i, ode, mujoco));
  }
  const nlohmann::json j = engine_agreement_json(engine_agreement(pairs, 0));
  EXPECT_EQ(j["pairs"], 50);
  EXPECT_EQ(j["both"], 20);
  EXPECT_EQ(j["ode_only"], 5);
  EXPECT_EQ(j["mujoco_only"], 10);
  EXPECT_EQ(j["neither"], 15);
  EXPECT_DOUBLE_EQ(j["agreement"].get<double>(), 0.7);
  EXPECT_NEAR(j["kappa"].get<double>(), 0.4, 1e-15);
  EXPECT_TRUE(j["kappa_undefined"].is_null());
  EXPECT_NEAR(j["mcnemar_p"].get<double>(), mcnemar_exact_p(5, 10), 1e-15);
  EXPECT_EQ(j["engines"], nlohmann::json({"ode", "mujoco"}));
  EXPECT_EQ(j["error_pairs"], 0);
  ASSERT_EQ(j["settings"].size(), 1u);
  EXPECT_EQ(j["settings"][0]["object"], "mug");
  EXPECT_EQ(j["settings"][0]["pairs"], 50);
  EXPECT_EQ(j["settings"][0]["strategies"].size(), 2u);
  EXPECT_EQ(j["settings"][0]["strategies"][0]["strategy"], "non_adaptive");
  ASSERT_EQ(j["disagreements"].size(), 15u);
  const nlohmann::json& first = j["disagreements"][0];
  EXPECT_EQ(first["offset_x_mm"], 20.0);
  EXPECT_EQ(first["ode_outcome"], "success");
  EXPECT_EQ(first["mujoco_outcome"], "failure");
  EXPECT_EQ(first["mujoco_reason"], "no_contact");
  EXPECT_EQ(first["ode_reason"], "");
  // a constant pair of engines: kappa null, with the reason
  const nlohmann::json c =
      engine_agreement_json(engine_agreement({pair("mug", "adaptive", 0, false, false)}, 0));
  EXPECT_TRUE(c["kappa"].is_null());
  EXPECT_EQ(c["kappa_undefined"], "both engines always fail");
}

}  // namespace
}  // namespace graspctl
