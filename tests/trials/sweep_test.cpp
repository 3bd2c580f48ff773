// The [sweep] table of campaign files: names and values are read, sorted and expanded into every
// combination once, with seeds that do not depend on the swept values; every mistake is refused
// naming the file, line and column; a hand sweeps the controller only; random sweeps (seeded,
// GRASPCTL_PROPERTY_SCALE raises the count) keep the product count, every combination exactly
// once and seeds independent of the values.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "controller/errors.hpp"
#include "sim/trial_parameters.hpp"
#include "tests/controller/property.hpp"
#include "tests/trials/campaign_error.hpp"
#include "trials/campaign.hpp"

namespace graspctl {
namespace {

// a sim campaign of 2 grasps x 2 offsets x 2 repetitions x 2 strategies; [sweep] goes at line 13
constexpr const char* kBase = R"(name = "s"
objects = ["glue_stick", "mug"]
forms = [2]
approaches = ["top"]
repetitions = 2
seed = 5
[grid]
x_mm = [0, 10]
y_mm = [0, 0]
step_mm = 10
[controller]
grasp_stiffness = 250.0
)";

TEST(Sweep, NamesAreSortedValuesKeptInOrderAndEveryCombinationExpanded) {
  const std::string text = std::string(kBase) + R"([sweep]
physics.table_friction = [0.3, 0.8]
"controller.closing_speed" = [0.05, 0.03, 0.08]
[sweep.object]
mass = [0.05]
)";
  const Campaign c = Campaign::from_toml(text, "c.toml");
  ASSERT_EQ(c.sweep.size(), 3u);
  EXPECT_EQ(c.sweep[0].first, "controller.closing_speed");
  EXPECT_EQ(c.sweep[0].second, (std::vector<double>{0.05, 0.03, 0.08}));
  EXPECT_EQ(c.sweep[1].first, "object.mass");
  EXPECT_EQ(c.sweep[2].first, "physics.table_friction");
  // the first name's values change slowest
  const auto combinations = c.sweep_combinations();
  ASSERT_EQ(combinations.size(), 6u);
  EXPECT_EQ(c.sweep_combinations_count(), 6u);
  EXPECT_EQ(combinations[0][0].second, 0.05);
  EXPECT_EQ(combinations[0][2].second, 0.3);
  EXPECT_EQ(combinations[1][0].second, 0.05);
  EXPECT_EQ(combinations[1][2].second, 0.8);
  EXPECT_EQ(combinations[2][0].second, 0.03);
  EXPECT_EQ(combinations[5][0].second, 0.08);
  EXPECT_EQ(combinations[5][2].second, 0.8);

  const auto trials = c.expand();
  ASSERT_EQ(trials.size(), 2u * 6u * 2u * 2u * 2u);
  EXPECT_EQ(c.trial_count(), trials.size());
  // per grasp, per combination: the first 8 trials are the first combination's
  EXPECT_EQ(trials[0].params,
            R"({"controller.closing_speed":0.05,"object.mass":0.05,"physics.table_friction":0.3})");
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(trials[static_cast<std::size_t>(i)].params, trials[0].params);
    EXPECT_EQ(trials[static_cast<std::size_t>(i)].object, "glue_stick");
  }
  EXPECT_NE(trials[8].params, trials[0].params);
  EXPECT_EQ(trials[48].object, "mug");
  EXPECT_EQ(trials[48].params, trials[0].params);
  // pairs stay neighbours; a swept value does not change the seed
  for (std::size_t i = 0; i < trials.size(); i += 2) {
    EXPECT_EQ(trials[i].strategy, "adaptive");
    EXPECT_EQ(trials[i + 1].strategy, "non_adaptive");
    EXPECT_EQ(trials[i].seed, trials[i + 1].seed);
    EXPECT_EQ(trials[i].params, trials[i + 1].params);
  }
  EXPECT_EQ(trials[0].seed, trials[8].seed);
  EXPECT_EQ(trials[0].seed, trials[40].seed);
  // and the seeds are those of the same campaign without a sweep
  const auto unswept = Campaign::from_toml(kBase, "c.toml").expand();
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(unswept[i].seed, trials[i].seed);
    EXPECT_EQ(unswept[i].params, "{}");
  }
}

TEST(Sweep, TheSweepIsPartOfThePlanAndAPlanWithoutOneReadsAsBefore) {
  const Campaign plain = Campaign::from_toml(kBase, "c.toml");
  EXPECT_EQ(plain.plan_json().find("sweep"), std::string::npos);
  const std::string swept = std::string(kBase) + "[sweep]\nobject.friction = [0.3, 0.8]\n";
  const Campaign a = Campaign::from_toml(swept, "c.toml");
  EXPECT_NE(a.plan_json().find(R"("sweep":{"object.friction":[0.3,0.8]})"), std::string::npos)
      << a.plan_json();
  // the quoted and the dotted name are one plan
  EXPECT_EQ(a.plan_json(),
            Campaign::from_toml(std::string(kBase) + "[sweep]\n\"object.friction\" = [0.3, 0.8]\n",
                                "d.toml")
                .plan_json());
  // another value, or the values in another order, is another plan
  for (const char* other : {"[0.3, 0.7]", "[0.8, 0.3]", "[0.3]"}) {
    const Campaign b = Campaign::from_toml(
        std::string(kBase) + fmt::format("[sweep]\nobject.friction = {}\n", other), "c.toml");
    EXPECT_NE(a.plan_json(), b.plan_json()) << other;
  }
}

TEST(Sweep, EveryMistakeNamesTheFileLineAndColumn) {
  struct Case {
    std::string sweep;  // the lines after [sweep] (line 13)
    std::string where;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"object.frictio = [0.3]", "c.toml:14:8:", "'object.frictio': unknown"},
      {"closing_speed = [0.03]", "c.toml:14:1:", "named with its group: controller.closing_speed"},
      {"controller = [0.3]", "c.toml:14:1:", "'controller': that is a group"},
      {"\"\" = [1]", "c.toml:14:1:", "an empty parameter name"},
      {"step = [0.001]", "c.toml:14:1:", "named with its group: physics.step"},
      {"physics.step = [0.0005, 0.0004]",
       "c.toml:14:25:", "the setting physics.step = 0.0004 cannot run: the control cycle 0.001 s"},
      {"controller.cycle_period = [0.001, 0.002]\nphysics.step = [0.0005, 0.0008]",
       "c.toml:15:25:", "controller.cycle_period = 0.001, physics.step = 0.0008 cannot run"},
      {"controller.closing_speed = [0.02, 9007199254740993]",
       "c.toml:14:35:", "9007199254740993 is an integer beyond 2^53"},
      {"trial.max_tilt = [0.1]", "c.toml:14:7:", "success criterion"},
      {"colour.red = [1]", "c.toml:14:8:", "unknown group 'colour'"},
      {"object.friction = [0.3, 2]", "c.toml:14:25:", "2 is outside its range [0.05, 1.5]"},
      {"controller.contact_window = [4, 8.5]", "c.toml:14:33:", "expected a whole number"},
      {"object.friction = []", "c.toml:14:19:", "the list is empty"},
      {"object.friction = 0.3", "c.toml:14:19:", "expected a list of numbers"},
      {"object.friction = [0.3, \"x\"]", "c.toml:14:25:", "expected a number, found a string"},
      {"object.friction = [0.3, 0.3]", "c.toml:14:25:", "the value 0.3 is listed twice"},
      {"\"object.friction\" = [0.3]\nobject.friction = [0.4]", "c.toml:15:", "listed twice"},
      {"controller.grasp_stiffness = [200, 300]",
       "c.toml:14:12:", "also set in [controller] (line 12)"},
      {"trial.hold_time = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
       "trial.lift_time = [1, 2, 3, 4, 5]\n"
       "trial.squeeze_wait = [0, 1, 2, 3, 4, 5]\n"
       "trial.torque_noise = [0, 0.01, 0.02, 0.03, 0.04]\n"
       "trial.closing_timeout = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
       "trial.friction_spread = [0, 0.1]\n"
       "trial.placement_jitter = [0, 0.001, 0.002, 0.003, 0.004]",
       "c.toml:13:1:", "more than the 2000000 a campaign may have"},
  };
  for (const Case& c : cases) {
    const std::string msg = test::campaign_error(std::string(kBase) + "[sweep]\n" + c.sweep + "\n");
    EXPECT_EQ(msg.rfind("campaign " + c.where, 0), 0u) << c.sweep << ": " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.sweep << ": " << msg;
  }
  EXPECT_NE(
      test::campaign_error("sweep = 3\n" + std::string(kBase)).find("sweep: expected a table"),
      std::string::npos);
  // [controller] values are checked where they stand, with the parameter's range
  std::string bad = kBase;
  bad.replace(bad.find("250.0"), 5, "9999.0");
  const std::string msg = test::campaign_error(bad);
  EXPECT_EQ(msg.rfind("campaign c.toml:12:19: controller:", 0), 0u) << msg;
  EXPECT_NE(msg.find("(0, 2200] N/m"), std::string::npos) << msg;
}

TEST(Sweep, AHandSweepsTheControllerOnly) {
  for (const char* backend : {"emulator", "can:can0"}) {
    const std::string head = fmt::format("backend = \"{}\"\n", backend);
    EXPECT_NO_THROW(Campaign::from_toml(
        head + kBase + "[sweep]\ncontroller.closing_speed = [0.03, 0.05]\n", "h.toml"));
    for (const char* world :
         {"physics.table_friction = [0.3]", "trial.hold_time = [2]", "object.mass = [0.1]"}) {
      const std::string msg = test::campaign_error(head + kBase + "[sweep]\n" + world + "\n");
      EXPECT_NE(msg.find("c.toml:15:"), std::string::npos) << msg;
      EXPECT_NE(msg.find("is a hand, which honours controller parameters only"), std::string::npos)
          << msg;
    }
  }
}

TEST(Sweep, TheShippedExampleIsSmallAndSweeps) {
  const Campaign c = Campaign::preset("sweep-example");
  EXPECT_FALSE(c.sweep.empty());
  EXPECT_EQ(c.strategies.size(), 2u);
  EXPECT_LE(c.trial_count(), 40u);
  EXPECT_GE(c.sweep_combinations_count(), 2u);
}

// a value of p drawn inside its range (whole numbers for a count); the control cycle and the
// physics step from values of which every cycle is a whole number of steps, since a setting
// where it is not is refused (Sweep.EveryMistakeNamesTheFileLineAndColumn)
double random_value(const TrialParameter& p, std::mt19937_64& rng) {
  if (p.name == "physics.step" || p.name == "controller.cycle_period") {
    const std::vector<double> steps = {0.0001, 0.0002, 0.00025, 0.0005};
    const std::vector<double> cycles = {0.001, 0.002, 0.005, 0.01};
    const auto& from = p.name == "physics.step" ? steps : cycles;
    return from[rng() % from.size()];
  }
  if (p.whole)
    return static_cast<double>(
        std::uniform_int_distribution<long>(static_cast<long>(std::ceil(p.range.min)),
                                            static_cast<long>(std::floor(p.range.max)))(rng));
  // inside the ends, so that an open end is never drawn
  const double lo = p.range.min + 1e-6 * (p.range.max - p.range.min);
  const double hi = p.range.max - 1e-6 * (p.range.max - p.range.min);
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

TEST(Sweep, RandomSweepsExpandToEveryCombinationOnceWithSeedsIndependentOfTheValues) {
  std::mt19937_64 rng(20260415);
  const auto& all = trial_parameters();
  const int cases = testing::property_cases(200);
  for (int k = 0; k < cases; ++k) {
    // one to three parameters with one to four distinct values each
    std::set<std::size_t> picked;
    const int names = std::uniform_int_distribution<int>(1, 3)(rng);
    while (static_cast<int>(picked.size()) < names)
      picked.insert(std::uniform_int_distribution<std::size_t>(0, all.size() - 1)(rng));
    std::map<std::string, std::vector<double>> declared;
    std::string sweep = "[sweep]\n";
    for (std::size_t i : picked) {
      const TrialParameter& p = all[i];
      std::vector<double> values;
      const int n = std::uniform_int_distribution<int>(1, 4)(rng);
      for (int attempt = 0; attempt < 50 && static_cast<int>(values.size()) < n; ++attempt) {
        const double v = random_value(p, rng);
        if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
      }
      std::string list;
      for (double v : values)
        list += fmt::format("{}{:.17g}", list.empty() ? "" : ", ", v);
      // dotted or quoted, as a user may write either
      sweep += rng() % 2 == 0 ? fmt::format("{} = [{}]\n", p.name, list)
                              : fmt::format("\"{}\" = [{}]\n", p.name, list);
      declared[p.name] = values;
    }
    const int reps = std::uniform_int_distribution<int>(1, 2)(rng);
    const bool two_grasps = rng() % 2 == 0;
    const int x_max = std::uniform_int_distribution<int>(0, 2)(rng) * 10 - 10;  // -10, 0 or 10
    const auto cells = static_cast<std::size_t>((x_max + 10) / 10) + 1;
    const std::string text = fmt::format(
        "name = \"p{}\"\nobjects = [{}]\nforms = [2]\napproaches = [\"top\"]\nrepetitions = "
        "{}\nseed = {}\n[grid]\nx_mm = [-10, {}]\ny_mm = [0, 0]\nstep_mm = 10\n{}",
        k, two_grasps ? "\"glue_stick\", \"mug\"" : "\"mug\"", reps, rng() >> 2, x_max, sweep);
    Campaign c;
    try {
      c = Campaign::from_toml(text, "p.toml");
    } catch (const ConfigError& e) {
      FAIL() << "case " << k << ": " << e.what() << "\n" << text;
    }
    std::size_t product = 1;
    for (const auto& [name, values] : declared)
      product *= values.size();
    ASSERT_EQ(c.sweep_combinations_count(), product) << text;
    const auto trials = c.expand();
    ASSERT_EQ(trials.size(), c.grasps.size() * product * static_cast<std::size_t>(reps) * cells * 2)
        << text;
    ASSERT_EQ(trials.size(), c.trial_count());
    // every combination exactly once per grasp, repetition, offset and strategy
    using Where = std::tuple<std::string, int, double, double, std::string>;
    std::map<Where, std::set<std::string>> seen;
    std::map<std::tuple<std::string, int, double, double>, std::set<std::int64_t>> seeds;
    for (const PlannedTrial& t : trials) {
      const Where w{t.object, t.repetition, t.offset_x_mm, t.offset_y_mm, t.strategy};
      EXPECT_TRUE(seen[w].insert(t.params).second) << "a combination twice: " << t.params;
      seeds[{t.object, t.repetition, t.offset_x_mm, t.offset_y_mm}].insert(t.seed);
      // the combination's values are the declared ones, for every name
      const auto values = decode_params(t.params);
      ASSERT_EQ(values.size(), declared.size()) << t.params;
      for (const auto& [name, v] : values) {
        const auto& list = declared.at(name);
        EXPECT_NE(std::find(list.begin(), list.end(), v), list.end()) << name << " = " << v;
      }
    }
    for (const auto& [w, combos] : seen)
      EXPECT_EQ(combos.size(), product);
    // one seed per grasp, repetition and offset, whatever the swept values and the strategy
    for (const auto& [where, s] : seeds)
      EXPECT_EQ(s.size(), 1u);
    EXPECT_EQ(seeds.size() * product * 2, trials.size());
  }
}

}  // namespace
}  // namespace graspctl
