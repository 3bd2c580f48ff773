// The approach a planner would plan, through the binary: no part but the fingertip pads strikes
// the object on the way down at offsets the plan absorbs, and the arm lifts only once the grasp
// is made (docs/controller.md, The grasp plan; docs/simulation.md, One trial). Each case is one
// `graspctl trial --json`, about a second.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

nlohmann::json trial(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"trial", "--json"};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult r = run_graspctl(argv);
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

// The spray bottle displaced 30 mm along the closing direction, either way: the 5-finger plan
// reports its approach clear, and in the trial only the pads touch the bottle before the closing.
// (Grasped at two thirds of its height, the middle finger's proximal link struck it from +4 mm
// on and the thumb's from -25 mm.)
TEST(ApproachCli, TheFiveFingerDescentClearsTheBottleDisplaced30mm) {
  for (const char* offset : {"--offset=30,0", "--offset=-30,0", "--offset=0,0"}) {
    const nlohmann::json j =
        trial({"--object", "spray_bottle", "--form", "5", offset, "--seed", "1"});
    SCOPED_TRACE(offset);
    EXPECT_TRUE(j["plan"]["clear"].get<bool>());
    EXPECT_TRUE(j["plan"]["exposed"].is_null());
    EXPECT_TRUE(j["metrics"]["approach_strike"].is_null()) << j["metrics"]["approach_strike"];
  }
}

// The 2-finger glue stick at the edge of the planned error: its pads only, before the closing.
TEST(ApproachCli, TheGlueStickAtTheEdgeOfThePlannedErrorMeetsOnlyAPad) {
  for (const char* offset : {"--offset=40,0", "--offset=-40,0"}) {
    const nlohmann::json j = trial({offset, "--seed", "1"});
    SCOPED_TRACE(offset);
    EXPECT_TRUE(j["metrics"]["approach_strike"].is_null()) << j["metrics"]["approach_strike"];
  }
}

// The 3-finger adaptive grasp 10 mm across the closing direction: the arm waits until every
// finger has touched or given up (it lifted while the index was still drawn, and all of these
// slid out).
TEST(ApproachCli, TheThreeFingerGraspHoldsTheStick10mmAcross) {
  int held = 0;
  for (const char* offset : {"--offset=0,10", "--offset=0,-10"}) {
    for (const char* seed : {"1", "2"}) {
      const nlohmann::json j = trial({"--form", "3", offset, "--seed", seed});
      held += j["outcome"] == "success" ? 1 : 0;
    }
  }
  EXPECT_EQ(held, 4);
}

// The 5-finger adaptive grasp of the spray bottle 10 mm off: the squeeze stops before the
// thumb, which every grasp spring pulls, saturates, so the bottle does not turn in the hand (with
// the unbounded squeeze it turned to 90 deg and dropped here, and 11 deg at the other offsets).
TEST(ApproachCli, TheFiveFingerAdaptiveGraspHoldsTheBottleUpright) {
  for (const char* offset : {"--offset=10,0", "--offset=-20,0"}) {
    const nlohmann::json j =
        trial({"--object", "spray_bottle", "--form", "5", offset, "--seed", "1"});
    SCOPED_TRACE(offset);
    EXPECT_EQ(j["outcome"], "success") << j["failure_reason"];
    EXPECT_LT(j["metrics"]["final_tilt_deg"].get<double>(), 5.0);
  }
}

// An object of the catalogue beside the paper's two: the soda can from the top with 3 fingers,
// grasped where the rule allows and held at 20 mm off.
TEST(ApproachCli, TheSodaCanIsGraspedWhereTheRuleAllows) {
  const nlohmann::json j =
      trial({"--object", "soda_can", "--form", "3", "--offset=20,0", "--seed", "1"});
  EXPECT_TRUE(j["plan"]["clear"].get<bool>());
  EXPECT_GT(j["plan"]["grasp_height_mm"].get<double>(), 61.0);  // above half its 122 mm
  EXPECT_TRUE(j["metrics"]["approach_strike"].is_null());
  EXPECT_EQ(j["outcome"], "success") << j["failure_reason"];
}

}  // namespace
}  // namespace graspctl::test
