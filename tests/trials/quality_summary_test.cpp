// The quality part of the summaries: quartiles against hand-computed values and, on seeded
// random samples, their order and bounds; a setting's records summarised per strategy and
// compared pair by pair (only pairs that both held count).
#include "trials/quality_summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tests/controller/property.hpp"

namespace graspctl {
namespace {

TEST(Quartiles, MatchHandComputedValues) {
  // positions p (n - 1): 0.75, 1.5, 2.25 of 1 2 4 8
  const Quartiles q = quartiles({8.0, 1.0, 4.0, 2.0});
  EXPECT_EQ(q.n, 4);
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.q3, 5.0);
  const Quartiles one = quartiles({0.5, std::nan("")});  // NaN is not a value
  EXPECT_EQ(one.n, 1);
  EXPECT_DOUBLE_EQ(one.q1, 0.5);
  EXPECT_DOUBLE_EQ(one.q3, 0.5);
  const Quartiles none = quartiles({});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.median));
}

TEST(Quartiles, AreOrderedWithinTheSampleAndIgnoreItsOrder) {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> value(-5.0, 5.0);
  const int cases = graspctl::testing::property_cases(500);
  for (int i = 0; i < cases; ++i) {
    std::vector<double> v(1 + rng() % 40);
    for (double& x : v)
      x = value(rng);
    const Quartiles q = quartiles(v);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    ASSERT_LE(*lo, q.q1) << "case " << i;
    ASSERT_LE(q.q1, q.median) << "case " << i;
    ASSERT_LE(q.median, q.q3) << "case " << i;
    ASSERT_LE(q.q3, *hi) << "case " << i;
    // half the values at most lie below the median, half at most above it
    const auto below = std::count_if(v.begin(), v.end(), [&](double x) { return x < q.median; });
    const auto above = std::count_if(v.begin(), v.end(), [&](double x) { return x > q.median; });
    ASSERT_LE(2 * below, static_cast<long>(v.size())) << "case " << i;
    ASSERT_LE(2 * above, static_cast<long>(v.size())) << "case " << i;
    std::shuffle(v.begin(), v.end(), rng);
    const Quartiles again = quartiles(v);
    ASSERT_EQ(again.median, q.median) << "case " << i;
  }
}

QualityRecord record(const std::string& strategy, double x, bool success, double epsilon,
                     std::optional<bool> passed) {
  QualityRecord r;
  r.setting = {"glue_stick", 2, "top", "{}"};
  r.strategy = strategy;
  r.offset_x_mm = x;
  r.success = success;
  r.grasp_epsilon = epsilon;
  r.disturbance = "bump";
  r.disturbance_passed = passed;
  r.pull_held_n.fill(std::nan(""));
  return r;
}

TEST(SettingQuality, SummarisesTheGraspsHeldAndComparesThePairsThatBothHeld) {
  const std::vector<QualityRecord> records{
      record("adaptive", 0, true, 0.03, true),   record("non_adaptive", 0, true, 0.02, false),
      record("adaptive", 10, true, 0.01, true),  record("non_adaptive", 10, true, 0.02, true),
      record("adaptive", 20, true, 0.04, false), record("non_adaptive", 20, false, 0.0, {}),
      record("adaptive", 30, false, 0.0, {}),    record("non_adaptive", 30, false, 0.0, {})};
  const SettingQuality q = setting_quality(records, {"glue_stick", 2, "top", "{}"});
  ASSERT_TRUE(q.measured());
  // the failures' epsilon is left out: the quality of the grasps held
  EXPECT_EQ(q.adaptive.epsilon.n, 3);
  EXPECT_DOUBLE_EQ(q.adaptive.epsilon.median, 0.03);
  EXPECT_EQ(q.non_adaptive.epsilon.n, 2);
  EXPECT_DOUBLE_EQ(q.non_adaptive.epsilon.median, 0.02);
  EXPECT_EQ(q.adaptive.disturbance, "bump");
  EXPECT_EQ(q.adaptive.tested, 3);
  EXPECT_EQ(q.adaptive.passed, 2);
  EXPECT_EQ(q.non_adaptive.tested, 2);
  EXPECT_EQ(q.non_adaptive.passed, 1);
  // pairs at 0 and 10 mm both held; adaptive higher at 0, lower at 10
  EXPECT_EQ(q.paired.pairs, 2);
  EXPECT_EQ(q.paired.adaptive_higher, 1);
  EXPECT_EQ(q.paired.non_adaptive_higher, 1);
  EXPECT_DOUBLE_EQ(q.paired.sign_p(), 1.0);
  EXPECT_EQ(q.paired.tested, 2);
  EXPECT_EQ(q.paired.both_passed, 1);
  EXPECT_EQ(q.paired.adaptive_only, 1);
  EXPECT_EQ(q.paired.non_adaptive_only, 0);
  const std::string text = quality_text(q, "glue_stick, 2 fingers, top");
  EXPECT_NE(text.find("adaptive 0.0300 (0.0200 to 0.0350, n 3)"), std::string::npos) << text;
  EXPECT_NE(text.find("passed adaptive 2/3 (67%), non-adaptive 1/2 (50%)"), std::string::npos)
      << text;
  EXPECT_EQ(quality_json(q)["paired"]["adaptive_only_passed"], 1);
  // another setting's records say nothing of this one
  EXPECT_FALSE(setting_quality(records, {"glue_stick", 3, "top", "{}"}).measured());
}

// pull6: the held forces compared direction by direction on the pairs that both held and were
// both pulled that way (a pull that a stop cut short has no force and no pair)
TEST(SettingQuality, ComparesThePullsDirectionByDirection) {
  std::vector<QualityRecord> records;
  const double nan = std::nan("");
  const std::array<std::array<double, 6>, 3> adaptive{{{3.0, 3.0, 2.0, 2.0, 1.0, 1.0},
                                                       {3.0, nan, 2.0, 2.0, 1.0, 1.0},
                                                       {1.0, 3.0, 2.0, 2.0, 1.0, 1.0}}};
  const std::array<std::array<double, 6>, 3> non_adaptive{{{2.0, 2.0, 2.0, 1.0, 1.0, 1.0},
                                                           {2.0, 2.0, 2.0, 1.0, 1.0, 1.0},
                                                           {2.0, 2.0, 2.0, 1.0, 1.0, 1.0}}};
  for (std::size_t i = 0; i < 3; ++i) {
    for (const bool a : {true, false}) {
      QualityRecord r =
          record(a ? "adaptive" : "non_adaptive", 10.0 * static_cast<double>(i), true, 0.02, false);
      r.disturbance = "pull6";
      r.pull_held_n = a ? adaptive[i] : non_adaptive[i];
      records.push_back(r);
    }
  }
  const SettingQuality q = setting_quality(records, {"glue_stick", 2, "top", "{}"});
  EXPECT_EQ(q.paired.pull_pairs, (std::array<int, 6>{3, 2, 3, 3, 3, 3}));
  EXPECT_EQ(q.paired.pull_adaptive_higher, (std::array<int, 6>{2, 2, 0, 3, 0, 0}));
  EXPECT_EQ(q.paired.pull_non_adaptive_higher, (std::array<int, 6>{1, 0, 0, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(q.paired.pull_sign_p(0), 1.0);
  EXPECT_DOUBLE_EQ(q.paired.pull_sign_p(3), 0.25);  // 3 of 3: 2 / 2^3
  EXPECT_DOUBLE_EQ(q.adaptive.pull_held_n[0].median, 3.0);
  EXPECT_EQ(q.adaptive.pull_held_n[1].n, 2);
  const std::string text = quality_text(q, "s");
  EXPECT_NE(text.find("exact sign test: +x 2/1 of 3 (p = 1), -x 2/0 of 2 (p = 0.5)"),
            std::string::npos)
      << text;
  EXPECT_EQ(quality_json(q)["paired"]["pull_held_n"]["-y"]["adaptive_higher"], 3);
}

}  // namespace
}  // namespace graspctl
