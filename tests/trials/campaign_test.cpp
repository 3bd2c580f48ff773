// Campaign files: every feature parses, every mistake is refused with file:line:column, the
// plan expands into the right trials with shared seeds for pairs, and the presets load.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "protocol/trial_plan.hpp"
#include "sim/scene.hpp"
#include "tests/trials/campaign_error.hpp"
#include "trials/campaign.hpp"

namespace graspctl {
namespace {

constexpr const char* kFull = R"(name = "t1"
label = "a label"
description = "a description"
operator = "ana"
backend = "can:can0"
seed = 42
repetitions = 3
strategies = ["non-adaptive", "adaptive"]
objects = ["glue_stick", "mug"]
forms = [2, 3]
approaches = ["top", "side"]

[grid]
x_mm = [-10, 10]
y_mm = [0, 5]
step_mm = 5

[controller]
grasp_stiffness = 300.0
safe_distance = 0.025
)";

TEST(Campaign, EveryFieldIsRead) {
  const Campaign c = Campaign::from_toml(kFull, "c.toml");
  EXPECT_EQ(c.name, "t1");
  EXPECT_EQ(c.label, "a label");
  EXPECT_EQ(c.operator_name, "ana");
  EXPECT_EQ(c.backend, "can:can0");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_EQ(c.repetitions, 3);
  ASSERT_EQ(c.strategies.size(), 2u);
  EXPECT_EQ(c.strategies[0], Strategy::kAdaptive);
  EXPECT_EQ(c.grasps.size(), 8u);  // 2 objects x 2 forms x 2 approaches
  ASSERT_TRUE(c.is_grid());
  EXPECT_DOUBLE_EQ(std::get<GridPlacement>(c.placement).step_mm, 5.0);
  ASSERT_EQ(c.controller.size(), 2u);
  EXPECT_EQ(c.controller[0].first, "grasp_stiffness");
  // 5 x 2 cells, 3 repetitions, 8 grasps, 2 strategies
  EXPECT_EQ(c.trial_count(), 5u * 2u * 3u * 8u * 2u);
  EXPECT_EQ(c.expand().size(), c.trial_count());
}

constexpr const char* kRandom = R"(name = "r"
strategies = ["adaptive"]
[[grasps]]
object = "glue_stick"
forms = [2]
approaches = ["top"]
[[grasps]]
objects = ["spray_bottle", "mug"]
forms = [5]
approaches = ["side"]
[random]
count = 7
radius_mm = 20
)";

TEST(Campaign, GraspTablesAndRandomPlacements) {
  const Campaign c = Campaign::from_toml(kRandom, "r.toml");
  EXPECT_EQ(c.grasps.size(), 3u);
  EXPECT_FALSE(c.is_grid());
  const auto trials = c.expand();
  ASSERT_EQ(trials.size(), 21u);
  std::set<std::pair<double, double>> offsets;
  for (const auto& t : trials) {
    EXPECT_LE(std::hypot(t.offset_x_mm, t.offset_y_mm), 20.0 + 0.01);
    if (t.object == "mug") offsets.insert({t.offset_x_mm, t.offset_y_mm});
  }
  EXPECT_EQ(offsets.size(), 7u);  // seven distinct placements
  // the same file expands the same way
  const auto again = Campaign::from_toml(kRandom, "r.toml").expand();
  for (std::size_t i = 0; i < trials.size(); ++i) {
    EXPECT_EQ(trials[i].seed, again[i].seed);
    EXPECT_DOUBLE_EQ(trials[i].offset_x_mm, again[i].offset_x_mm);
  }
}

// An ellipse (across_mm): every placement within it, the disk's placements scaled across, so the
// same seed draws the same angles and radii; a semi-axis beyond the reach is refused by name.
TEST(Campaign, RandomPlacementsInAnEllipseScaleTheDisksAcross) {
  const std::string ellipse = std::string(kRandom) + "across_mm = 5\n";
  const auto disk = Campaign::from_toml(kRandom, "r.toml").expand();
  const auto stretched = Campaign::from_toml(ellipse, "e.toml").expand();
  ASSERT_EQ(disk.size(), stretched.size());
  double widest = 0.0;
  for (std::size_t i = 0; i < disk.size(); ++i) {
    const auto& t = stretched[i];
    EXPECT_LE(std::hypot(t.offset_x_mm / 20.0, t.offset_y_mm / 5.0), 1.0 + 1e-3);
    EXPECT_DOUBLE_EQ(t.offset_x_mm, disk[i].offset_x_mm);
    EXPECT_NEAR(t.offset_y_mm, disk[i].offset_y_mm / 4.0, 0.01);
    widest = std::max(widest, std::abs(t.offset_x_mm));
  }
  EXPECT_GT(widest, 10.0);  // the draws reach out along x
  EXPECT_NE(
      test::campaign_error(std::string(kRandom) + "across_mm = 90\n").find("random.across_mm"),
      std::string::npos);
}

TEST(Campaign, PairsShareSeedsAndSettingsDoNot) {
  const auto trials = Campaign::from_toml(kFull, "c.toml").expand();
  std::map<std::tuple<std::string, int, std::string, double, double, int>, std::set<std::int64_t>>
      seeds;
  std::set<std::int64_t> all;
  for (const auto& t : trials) {
    EXPECT_GE(t.seed, 0);
    seeds[{t.object, t.form, t.approach, t.offset_x_mm, t.offset_y_mm, t.repetition}].insert(
        t.seed);
    all.insert(t.seed);
  }
  for (const auto& [key, s] : seeds)
    EXPECT_EQ(s.size(), 1u);            // both strategies, one seed
  EXPECT_EQ(all.size(), seeds.size());  // every setting its own seed
  // positions are 0..n-1 and the two trials of a pair are neighbours
  for (std::size_t i = 0; i < trials.size(); ++i)
    EXPECT_EQ(trials[i].position, static_cast<int>(i));
  EXPECT_EQ(trials[0].strategy, "adaptive");
  EXPECT_EQ(trials[1].strategy, "non_adaptive");
  EXPECT_EQ(trials[0].seed, trials[1].seed);
}

TEST(Campaign, GridAxisIncludesBothEnds) {
  EXPECT_EQ(GridPlacement::axis(-50, 50, 5).size(), 21u);
  EXPECT_EQ(GridPlacement::axis(0, 0, 5), std::vector<double>{0.0});
  const auto a = GridPlacement::axis(-0.3, 0.3, 0.1);
  ASSERT_EQ(a.size(), 7u);
  EXPECT_DOUBLE_EQ(a[3], 0.0);
  EXPECT_DOUBLE_EQ(a[6], 0.3);
}

std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

TEST(Campaign, PlanJsonIsCanonical) {
  const Campaign a = Campaign::from_toml(kFull, "a.toml");
  std::string reordered = kFull;
  // same plan, keys in another order
  reordered.replace(reordered.find("seed = 42\n"), 10, "");
  reordered.insert(0, "seed = 42\n");
  const Campaign b = Campaign::from_toml(reordered, "b.toml");
  EXPECT_EQ(a.plan_json(), b.plan_json());
  std::string changed = kFull;
  changed.replace(changed.find("step_mm = 5"), 11, "step_mm = 2.5");
  EXPECT_NE(a.plan_json(), Campaign::from_toml(changed, "c.toml").plan_json());
}

// [disturbance]: read into SI units, kept in the plan only when there is one; the plan of a
// campaign without it is the same text as before the table existed
TEST(Campaign, DisturbanceTableIsReadAndPlanned) {
  const std::string sim = replace_first(kFull, "can:can0", "sim");
  const Campaign plain = Campaign::from_toml(sim, "c.toml");
  EXPECT_EQ(plain.disturbance.kind, DisturbanceKind::kNone);
  EXPECT_EQ(plain.plan_json().find("disturbance"), std::string::npos);
  const Campaign pulled = Campaign::from_toml(
      sim + "\n[disturbance]\nkind = \"pull6\"\nmagnitude = 4\nmove_threshold_mm = 3\n", "c.toml");
  EXPECT_EQ(pulled.disturbance.kind, DisturbanceKind::kPull6);
  EXPECT_DOUBLE_EQ(pulled.disturbance.magnitude, 4.0);
  EXPECT_DOUBLE_EQ(pulled.disturbance.move_threshold, 0.003);
  EXPECT_EQ(pulled.disturbance.duration, 0.0);  // the kind's default
  EXPECT_DOUBLE_EQ(pulled.disturbance.recover_time, DisturbanceParams{}.recover_time);
  EXPECT_NE(pulled.plan_json(), plain.plan_json());
  EXPECT_NE(pulled.plan_json().find(R"("disturbance":{"duration_s":0.0,"kind":"pull6")"),
            std::string::npos)
      << pulled.plan_json();
  const Campaign bumped = Campaign::from_toml(
      sim + "\n[disturbance]\nkind = \"bump\"\nduration_s = 0.05\nrecover_time_s = 1\n", "c.toml");
  EXPECT_EQ(bumped.disturbance.kind, DisturbanceKind::kBump);
  EXPECT_DOUBLE_EQ(bumped.disturbance.duration, 0.05);
  EXPECT_DOUBLE_EQ(bumped.disturbance.recover_time, 1.0);
}

TEST(Campaign, EnginesAreReadAndEachTrialRunsOnEvery) {
  const std::string sim = replace_first(kFull, "can:can0", "sim");
  const Campaign plain = Campaign::from_toml(sim, "c.toml");
  EXPECT_EQ(plain.engines, std::vector<Engine>{Engine::kOde});
  // a plan of ODE alone reads as plans did before there was a choice
  EXPECT_EQ(plain.plan_json().find("engines"), std::string::npos);
  for (const auto& t : plain.expand())
    EXPECT_EQ(t.engine, "ode");
  // (as a file that lists both engines gives it where the build has MuJoCo: the next test)
  Campaign both = plain;
  both.engines = {Engine::kOde, Engine::kMujoco};
  ASSERT_EQ(both.engines, (std::vector<Engine>{Engine::kOde, Engine::kMujoco}));
  EXPECT_NE(both.plan_json().find(R"("engines":["ode","mujoco"])"), std::string::npos);
  const auto one = plain.expand();
  const auto two = both.expand();
  ASSERT_EQ(two.size(), 2 * one.size());
  EXPECT_EQ(both.trial_count(), two.size());
  // per offset: ode's pair, then mujoco's, with one seed; ODE's trials as the plain plan's
  for (std::size_t i = 0; i < one.size(); i += 2) {
    const std::size_t j = 2 * i;
    EXPECT_EQ(two[j].engine, "ode");
    EXPECT_EQ(two[j + 2].engine, "mujoco");
    EXPECT_EQ(two[j + 3].engine, "mujoco");
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(two[j + k].seed, one[i].seed);
      EXPECT_EQ(two[j + k].offset_x_mm, one[i].offset_x_mm);
      EXPECT_EQ(two[j + k].position, static_cast<int>(j + k));
    }
    EXPECT_EQ(two[j + 2].strategy, one[i].strategy);
  }
  const Campaign single =
      Campaign::from_toml(replace_first(sim, "seed = 42", "seed = 42\nengine = \"ode\""), "c.toml");
  EXPECT_EQ(single.engines, std::vector<Engine>{Engine::kOde});
  EXPECT_EQ(single.plan_json(), plain.plan_json());
  // the emulator's hand is simulated on ODE; a hand's trials have no engine
  EXPECT_EQ(Campaign::from_toml(replace_first(kFull, "can:can0", "emulator"), "c.toml")
                .expand()
                .front()
                .engine,
            "ode");
  EXPECT_EQ(Campaign::from_toml(kFull, "c.toml").expand().front().engine, "");
}

TEST(Campaign, EngineMistakesAreRefusedWithFileLineAndColumn) {
  const std::string sim = replace_first(kFull, "can:can0", "sim");
  const auto with = [&](const std::string& line) {
    return test::campaign_error(replace_first(sim, "seed = 42", "seed = 42\n" + line));
  };
  EXPECT_NE(
      with(R"(engine = "bullet")").find("c.toml:7:10: engine: expected \"ode\" or \"mujoco\""),
      std::string::npos)
      << with(R"(engine = "bullet")");
  EXPECT_NE(
      with(R"(engines = ["ode", "ode"])").find("c.toml:7:19: engines: \"ode\" is listed twice"),
      std::string::npos)
      << with(R"(engines = ["ode", "ode"])");
  EXPECT_NE(with("engines = [1]").find("c.toml:7:12: engines: expected"), std::string::npos);
  EXPECT_NE(with("engine = \"ode\"\nengines = [\"ode\"]").find("not both"), std::string::npos);
  const std::string hand =
      test::campaign_error(replace_first(kFull, "seed = 42", "seed = 42\nengine = \"ode\""));
  EXPECT_NE(hand.find("c.toml:7:10: engine: backend 'can:can0' is a hand"), std::string::npos)
      << hand;
  // MuJoCo is an optional part of the build: refused, naming what is missing, where it is absent
  const std::string mujoco = with(R"(engine = "mujoco")");
  if (sim::engine_available(Engine::kMujoco)) {
    EXPECT_EQ(mujoco, "(no error)");
    const Campaign parsed = Campaign::from_toml(
        replace_first(sim, "seed = 42", "seed = 42\nengines = [\"mujoco\", \"ode\"]"), "c.toml");
    EXPECT_EQ(parsed.engines, (std::vector<Engine>{Engine::kOde, Engine::kMujoco}));
  } else {
    EXPECT_NE(mujoco.find("c.toml:7:10: engine: simulation: engine 'mujoco' is not in this build"),
              std::string::npos)
        << mujoco;
  }
}

struct BadCase {
  const char* name;
  std::string text;
  const char* expect;  // a part of the message
};

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos)
    ADD_FAILURE() << "fixture lacks: " << from;
  else
    text.replace(at, from.size(), to);
  return text;
}

TEST(Campaign, MistakesAreRefusedWithFileLineAndColumn) {
  const std::vector<BadCase> cases = {
      {"malformed", replace(kFull, "seed = 42", "seed = = 42"), "c.toml:6:"},
      {"unknown top key", replace(kFull, "seed = 42", "sead = 42"),
       "c.toml:6:1: sead: unknown key"},
      {"unknown grid key", replace(kFull, "step_mm = 5", "stepmm = 5"), "c.toml:16:1: grid.stepmm"},
      {"empty grid", replace(kFull, "x_mm = [-10, 10]", "x_mm = [10, -10]"), "grid is empty"},
      {"empty grid array", replace(kFull, "x_mm = [-10, 10]", "x_mm = []"), "grid.x_mm"},
      {"offset out of range", replace(kFull, "x_mm = [-10, 10]", "x_mm = [-10, 150]"),
       "within +-100 mm"},
      {"bad step", replace(kFull, "step_mm = 5", "step_mm = 0"), "grid.step_mm"},
      {"bad form", replace(kFull, "forms = [2, 3]", "forms = [2, 4]"), "c.toml:10:"},
      {"bad approach", replace(kFull, "\"side\"]", "\"below\"]"), "approaches"},
      {"bad strategy", replace(kFull, "\"non-adaptive\"", "\"lucky\""), "strategies"},
      {"twice strategy", replace(kFull, "\"non-adaptive\"", "\"adaptive\""), "listed twice"},
      {"zero repetitions", replace(kFull, "repetitions = 3", "repetitions = 0"),
       "c.toml:7:15: repetitions: expected an integer from 1 to 1000, found 0"},
      {"fraction repetitions", replace(kFull, "repetitions = 3", "repetitions = 2.5"),
       "expected an integer"},
      {"negative seed", replace(kFull, "seed = 42", "seed = -1"), "seed"},
      {"bad backend", replace(kFull, "can:can0", "usb"), "backend"},
      {"bad name", replace(kFull, "name = \"t1\"", "name = \"a b\""), "not a campaign name"},
      {"no name", replace(kFull, "name = \"t1\"\n", ""), "name: missing"},
      {"both placements", kFull + std::string("[random]\ncount = 2\nradius_mm = 5\n"),
       "exactly one"},
      {"no placement", std::string(kFull).substr(0, std::string(kFull).find("[grid]")),
       "exactly one"},
      {"random radius",
       replace(replace(kFull, "[grid]", "[random]\ncount = 3\nradius_mm = 0\n[x]"), "[x]",
               "[grid]"),
       "exactly one"},
      {"controller text", replace(kFull, "safe_distance = 0.025", "safe_distance = \"small\""),
       "controller.safe_distance: expected a number"},
      {"no grasps",
       replace(replace(replace(kFull, "objects = [\"glue_stick\", \"mug\"]\n", ""),
                       "forms = [2, 3]\n", ""),
               "approaches = [\"top\", \"side\"]\n", ""),
       "grasps: missing"},
      {"duplicate grasp", replace(kFull, "[\"glue_stick\", \"mug\"]", "[\"mug\", \"mug\"]"),
       "listed twice"},
      {"object and objects",
       replace(kFull,
               "objects = [\"glue_stick\", \"mug\"]\nforms = [2, 3]\napproaches = [\"top\", "
               "\"side\"]\n",
               "") +
           "[[grasps]]\nobject = \"glue_stick\"\nobjects = [\"mug\"]\nforms = [2]\n"
           "approaches = [\"top\"]\n",
       "grasps[0].objects: give either object = \"ID\" or objects = [...], not both"},
      {"disturbance on a hand", kFull + std::string("[disturbance]\nkind = \"bump\"\n"),
       "c.toml:21:1: disturbance: backend 'can:can0' is a hand"},
      {"disturbance kind", replace(kFull, "can:can0", "sim") + "[disturbance]\nkind = \"none\"\n",
       "c.toml:22:8: disturbance.kind: expected \"pull6\" or \"bump\", found \"none\""},
      {"disturbance magnitude",
       replace(kFull, "can:can0", "sim") + "[disturbance]\nkind = \"pull6\"\nmagnitude = -1\n",
       "c.toml:23:13: disturbance.magnitude: disturbance magnitude: expected 0.1 to 100"},
      {"disturbance threshold",
       replace(kFull, "can:can0", "sim") +
           "[disturbance]\nkind = \"pull6\"\nmove_threshold_mm = 80\n",
       "disturbance.move_threshold_mm: disturbance move_threshold_mm: expected 0.1 to 50 mm, "
       "found 80"},
      {"too many trials",
       replace(replace(kFull, "repetitions = 3", "repetitions = 1000"), "step_mm = 5",
               "step_mm = 0.1"),
       "more than"},
  };
  for (const BadCase& c : cases) {
    const std::string msg = test::campaign_error(c.text);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_EQ(msg.rfind("campaign c.toml:", 0), 0u) << c.name << ": " << msg;
  }
}

TEST(Campaign, RandomPlacementChecks) {
  const std::string base =
      "name = \"r\"\nobjects = [\"mug\"]\nforms = [3]\napproaches = "
      "[\"top\"]\n[random]\n";
  EXPECT_NE(test::campaign_error(base + "count = 0\nradius_mm = 5\n").find("random.count"),
            std::string::npos);
  EXPECT_NE(test::campaign_error(base + "count = 3\nradius_mm = -5\n").find("random.radius_mm"),
            std::string::npos);
  EXPECT_NE(
      test::campaign_error(base + "count = 3\nradius_mm = 5\nspread = 1\n").find("unknown key"),
      std::string::npos);
  EXPECT_NO_THROW(Campaign::from_toml(base + "count = 3\nradius_mm = 5\n", "r.toml"));
}

TEST(Campaign, MissingFileIsAConfigError) {
  EXPECT_THROW(Campaign::from_file("/nonexistent/campaign.toml"), ConfigError);
  EXPECT_THROW(Campaign::preset("no-such-preset"), ConfigError);
}

TEST(Campaign, PresetsShipWithTheirPlans) {
  const auto names = Campaign::preset_names();
  for (const char* n : {"demo", "paper-fig5", "paper-objects", "paper-side"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;

  const Campaign fig5 = Campaign::preset("paper-fig5");
  EXPECT_EQ(fig5.grasps.size(), 3u);
  EXPECT_EQ(fig5.repetitions, 10);
  EXPECT_EQ(fig5.trial_count(), 21u * 21u * 3u * 10u * 2u);

  const Campaign side = Campaign::preset("paper-side");
  ASSERT_EQ(side.grasps.size(), 1u);
  EXPECT_EQ(side.grasps[0].approach, Approach::kSide);
  EXPECT_EQ(side.grasps[0].form, 2);

  const Campaign objects = Campaign::preset("paper-objects");
  std::set<std::string> distinct;
  for (const auto& g : objects.grasps)
    distinct.insert(g.object);
  EXPECT_EQ(distinct.size(), 12u);
  const auto trials = objects.expand();
  EXPECT_EQ(std::count_if(trials.begin(), trials.end(),
                          [](const auto& t) { return t.strategy == "adaptive"; }),
            240);
  EXPECT_EQ(std::count_if(trials.begin(), trials.end(),
                          [](const auto& t) { return t.strategy == "non_adaptive"; }),
            240);

  const Campaign demo = Campaign::preset("demo");
  EXPECT_GE(demo.trial_count(), 40u);
  EXPECT_LE(demo.trial_count(), 100u);
}

// every grasp of the paper-objects preset can be planned with the form and approach the preset
// gives its object, at its expected place and at the edges of the preset's 30 mm placement disk
// (a low object once put the thumb's tip into the table: the planner may let a finger touch
// 20 mm below the others, but not where its tip meets the table)
TEST(Campaign, EveryPaperObjectGraspCanBePlanned) {
  const Campaign objects = Campaign::preset("paper-objects");
  ASSERT_EQ(objects.grasps.size(), 12u);
  for (const auto& g : objects.grasps) {
    for (double x : {-0.03, 0.0, 0.03}) {
      TrialSpec spec;
      spec.object = g.object;
      spec.form = g.form;
      spec.approach = g.approach;
      spec.offset_x = x;
      EXPECT_NO_THROW(plan_trial(spec, default_hand_model(), ObjectCatalogue::default_catalogue()))
          << g.object << " at " << x;
    }
  }
}

}  // namespace
}  // namespace graspctl
