// What a trial through a hand link records: a simulation that blows up behind the CAN link ends
// the trial as a blow-up (not as a hand fault), and the ODE messages of the simulated hand's
// steps are counted whichever thread steps it (the emulator's, behind a CanLink).
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/trial.hpp"
#include "tests/support/trial_compare.hpp"
#include "trials/can_link.hpp"

namespace graspctl {
namespace {

TEST(LinkRecords, ABlowUpBehindALinkEndsTheTrialAsABlowUp) {
  // the palm moves at up to about 0.15 m/s during the approach: a speed limit below that makes
  // the world "blow up" there, the way a runaway body does
  TrialOptions o;
  o.physics.max_speed = 0.1;
  const TrialSpec spec = test::glue_stick_spec(0.0, 0.0, 3);
  const TrialResult local = run_trial(spec, o);
  ASSERT_EQ(local.outcome, Outcome::kError);
  ASSERT_EQ(local.failure_reason, "blow_up");
  // it blew up in the approach, after the link's driver had started
  EXPECT_GT(local.metrics.simulated_time, o.settle_time);
  EXPECT_LT(local.metrics.simulated_time, o.settle_time + o.approach_time);
  o.hand_link = wire_link();
  const TrialResult wire = run_trial(spec, o);
  EXPECT_EQ(wire.outcome, Outcome::kError);
  EXPECT_EQ(wire.failure_reason, "blow_up");
  o.hand_link = can_link({});
  const TrialResult can = run_trial(spec, o);
  EXPECT_EQ(can.outcome, Outcome::kError);
  EXPECT_EQ(can.failure_reason, "blow_up");
  std::string why;
  EXPECT_TRUE(test::same_result(can, wire, why)) << why;
  std::printf("blew up at %.3f s in process, %.3f s through the CAN link\n",
              local.metrics.simulated_time, can.metrics.simulated_time);
}

}  // namespace
}  // namespace graspctl
