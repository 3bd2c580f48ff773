// The real-hand path without the simulation: this program links graspctl::hand_trial alone (the
// hand trial, the CAN link, the drivers, the protocol, the controller) and runs a whole trial
// through the CAN driver and the hand emulator on a virtual bus, serving a hand that is no ODE
// world. check_no_ode.cmake then shows that ODE is neither in its link graph nor in the program.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "tests/drivers/test_hand.hpp"
#include "trials/can_link.hpp"
#include "trials/hand_trial.hpp"

namespace graspctl {
namespace {

// an operator who places the object at once and calls every grasp a success
class QuickGuide final : public TrialGuide {
 public:
  int places = 0;
  int judges = 0;
  int cycles = 0;
  void place(const TrialSpec& /*spec*/) override { ++places; }
  GuideAnswer placed() noexcept override { return GuideAnswer::kGo; }
  void on_cycle(const TrialCycle& cycle) noexcept override {
    ++cycles;
    EXPECT_EQ(cycle.scene, nullptr);
  }
  void judge(const TrialResult& /*measured*/) override { ++judges; }
  GuideAnswer verdict(Verdict& out) noexcept override {
    out.outcome = Outcome::kSuccess;
    out.note = "held";
    out.operator_name = "tester";
    return GuideAnswer::kGo;
  }
};

HandTrialOptions short_script() {
  HandTrialOptions o;
  o.settle_time = 0.05;
  o.closing_timeout = 0.2;
  o.squeeze_wait = 0.05;
  o.release_time = 0.05;
  return o;
}

TEST(HandTrialWithoutOde, RunsATrialThroughTheCanDriverAndTheEmulator) {
  const HandModel& hand = default_hand_model();
  test::TestHand served(hand);
  CanLink link(served, CanLinkConfig{});
  QuickGuide guide;
  TrialSpec spec;
  spec.object = "glue_stick";
  spec.form = 2;
  const TrialResult r = run_hand_trial(spec, link.driver(), guide, short_script());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.failure_reason;
  EXPECT_EQ(r.judged_by, "tester");
  EXPECT_EQ(r.note, "held");
  EXPECT_EQ(guide.places, 1);
  EXPECT_EQ(guide.judges, 1);
  // settle, closing and release at 1 kHz: hundreds of cycles through the bus
  EXPECT_GT(guide.cycles, 250);
  // nothing measures the object's pose on a hand
  EXPECT_TRUE(std::isnan(r.metrics.lift_height));
  EXPECT_GT(r.metrics.simulated_time, 0.25);
  // the served hand was commanded over the bus
  EXPECT_GT(served.writes(), 250);
}

TEST(HandTrialWithoutOde, RefusesWhatOnlyASimulatedWorldCanHonour) {
  const HandModel& hand = default_hand_model();
  test::TestHand served(hand);
  CanLink link(served, CanLinkConfig{});
  QuickGuide guide;
  TrialSpec spec;
  spec.params = {{"physics.table_friction", 0.3}};
  EXPECT_THROW(run_hand_trial(spec, link.driver(), guide, short_script()), ConfigError);
  spec.params = {{"no_such_parameter", 1.0}};
  EXPECT_THROW(run_hand_trial(spec, link.driver(), guide, short_script()), ConfigError);
  EXPECT_EQ(guide.places, 0);
}

}  // namespace
}  // namespace graspctl
