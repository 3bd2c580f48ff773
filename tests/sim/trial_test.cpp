// run_trial in-process: bad input is refused before anything runs, and the same trial replays
// to the last digit, also when several run at once in threads.
#include "sim/trial.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <thread>

#include "controller/errors.hpp"
#include "protocol/data_files.hpp"

namespace graspctl {
namespace {

// compares every metric bit for bit (NaN equals NaN)
bool same_bits(const TrialResult& a, const TrialResult& b) {
  const TrialMetrics& x = a.metrics;
  const TrialMetrics& y = b.metrics;
  auto eq = [](double u, double v) {
    return std::bit_cast<std::uint64_t>(u) == std::bit_cast<std::uint64_t>(v);
  };
  bool same = a.outcome == b.outcome && a.failure_reason == b.failure_reason &&
              eq(x.approach_displacement, y.approach_displacement) &&
              eq(x.approach_tilt, y.approach_tilt) &&
              x.first_contact_finger == y.first_contact_finger &&
              eq(x.first_contact_time, y.first_contact_time) && eq(x.lift_height, y.lift_height) &&
              eq(x.hold_slip, y.hold_slip) && eq(x.grasp_tilt, y.grasp_tilt) &&
              eq(x.final_tilt, y.final_tilt) && eq(x.lift_rotation, y.lift_rotation) &&
              eq(x.simulated_time, y.simulated_time);
  for (int f = 0; f < kMaxFingers; ++f) {
    same =
        same && eq(x.contact_time[f], y.contact_time[f]) && eq(x.grasp_force[f], y.grasp_force[f]);
  }
  return same;
}

TrialSpec offset_spec() {
  TrialSpec s;
  s.object = "glue_stick";
  s.form = 2;
  s.strategy = Strategy::kNonAdaptive;
  s.offset_x = 0.012;
  s.offset_y = -0.004;
  s.seed = 11;
  return s;
}

// a 2-finger grasp of the glue stick
TrialSpec stick_spec(Approach approach, Strategy strategy, double x, double y, std::uint64_t seed) {
  TrialSpec s;
  s.object = "glue_stick";
  s.form = 2;
  s.approach = approach;
  s.strategy = strategy;
  s.offset_x = x;
  s.offset_y = y;
  s.seed = seed;
  return s;
}

TEST(Trial, ReplaysExactlyAlsoInThreads) {
  const TrialSpec spec = offset_spec();
  const TrialResult first = run_trial(spec);
  EXPECT_NE(first.outcome, Outcome::kError) << first.failure_reason;
  EXPECT_GT(first.metrics.simulated_time, 2.0);
  TrialResult t1, t2;
  std::thread a([&] { t1 = run_trial(spec); });
  std::thread b([&] { t2 = run_trial(spec); });
  a.join();
  b.join();
  EXPECT_TRUE(same_bits(first, t1));
  EXPECT_TRUE(same_bits(first, t2));
  // another seed is another trial (jitter, friction, noise)
  TrialSpec other = spec;
  other.seed = 12;
  EXPECT_FALSE(same_bits(first, run_trial(other)));
}

// Lifted from the top, the glue stick hangs from two fingertips. The skin's patch resists spinning
// and rolling (PhysicsParams::finger_patch_radius, finger_rolling_resistance), as a soft fingertip
// does, and holds it within a degree or two. (Grasped at two thirds of its height, point contacts
// let it turn about their contact line by 35 deg at zero offset; grasped where the
// approach-clearance rule puts the fingertips, 9 mm below its top, they turn it by under a
// degree: 0.75 against the patch's 0.65 deg, seed 1. So the patch is asserted to act, not to
// halve the turn.)
TEST(Trial, SoftFingertipsHoldTheObjectsPoseInTheHand) {
  TrialSpec spec = stick_spec(Approach::kTop, Strategy::kAdaptive, 0.0, 0.0, 1);
  TrialOptions point;
  point.physics.finger_patch_radius = 0.0;
  point.physics.finger_rolling_resistance = 0.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    spec.seed = seed;
    const TrialResult soft = run_trial(spec);
    const TrialResult bare = run_trial(spec, point);
    ASSERT_EQ(soft.outcome, Outcome::kSuccess) << "seed " << seed << ": " << soft.failure_reason;
    EXPECT_LT(soft.metrics.lift_rotation, 2.0 * std::numbers::pi / 180.0) << "seed " << seed;
    EXPECT_NE(soft.metrics.lift_rotation, bare.metrics.lift_rotation) << "seed " << seed;
  }
}

// The grasp's quality comes from the fingers' contacts at the end: a held 2-finger grasp of soft
// fingertips is force closure (their skin resists the twist about the line between them; with
// point fingertips the same grasp is not), a trial that misses the object has no contact and
// epsilon 0, and switched off nothing is measured and nothing else changes.
TEST(Trial, MeasuresTheGraspsQualityFromItsContacts) {
  const TrialSpec spec = stick_spec(Approach::kTop, Strategy::kAdaptive, 0.0, 0.0, 2);
  const TrialOptions asked;
  const TrialResult held = run_trial(spec, asked);
  ASSERT_EQ(held.outcome, Outcome::kSuccess) << held.failure_reason;
  EXPECT_GE(held.metrics.grasp_contacts, 2);
  EXPECT_GT(held.metrics.grasp_epsilon, 0.0);
  EXPECT_GT(held.metrics.grasp_volume, 0.0);
  TrialOptions off;
  off.grasp_quality = false;
  const TrialResult plain = run_trial(spec, off);
  EXPECT_TRUE(same_bits(held, plain));
  EXPECT_TRUE(std::isnan(plain.metrics.grasp_epsilon));
  EXPECT_EQ(plain.metrics.grasp_contacts, -1);

  TrialOptions point = asked;
  point.physics.finger_patch_radius = 0.0;
  point.physics.finger_rolling_resistance = 0.0;
  const TrialResult bare = run_trial(spec, point);
  ASSERT_EQ(bare.metrics.grasp_contacts, 2) << bare.failure_reason;
  EXPECT_EQ(bare.metrics.grasp_epsilon, 0.0);

  // 60 mm off along y the fingers close beside the stick
  const TrialResult missed =
      run_trial(stick_spec(Approach::kTop, Strategy::kAdaptive, 0.0, 0.06, 2), asked);
  ASSERT_EQ(missed.failure_reason, "missed");
  EXPECT_EQ(missed.metrics.grasp_contacts, 0);
  EXPECT_EQ(missed.metrics.grasp_epsilon, 0.0);
}

// The disturbance test runs after a successful hold and leaves the outcome and every metric of
// the lift as they were: pull6 holds the glue stick to some force in each of the six directions,
// at most the ramp's end (10 weights); a light bump is recovered from, a hard one is not; a
// failed grasp is not disturbed.
TEST(Trial, DisturbsASuccessfulGraspAfterTheHoldWithoutChangingItsOutcome) {
  const TrialSpec spec = stick_spec(Approach::kTop, Strategy::kAdaptive, 0.0, 0.0, 2);
  const TrialResult plain = run_trial(spec);
  ASSERT_EQ(plain.outcome, Outcome::kSuccess) << plain.failure_reason;
  EXPECT_TRUE(std::isnan(plain.metrics.pull_held_force[0]));
  EXPECT_EQ(plain.metrics.bump_recovered, -1);

  TrialSpec pull = spec;
  pull.disturbance.kind = DisturbanceKind::kPull6;
  const TrialResult pulled = run_trial(pull);
  EXPECT_TRUE(same_bits(pulled, plain));
  const double peak = 10.0 * 0.040 * 9.81;
  for (std::size_t k = 0; k < kPullDirections.size(); ++k) {
    EXPECT_GT(pulled.metrics.pull_held_force[k], 0.0) << kPullDirections[k];
    EXPECT_LE(pulled.metrics.pull_held_force[k], peak + 1e-9) << kPullDirections[k];
    EXPECT_EQ(pulled.metrics.pull_moved[k], pulled.metrics.pull_held_force[k] < peak ? 1 : 0)
        << kPullDirections[k];
  }
  EXPECT_EQ(disturbance_passed(DisturbanceKind::kPull6, pulled.metrics),
            std::none_of(pulled.metrics.pull_moved.begin(), pulled.metrics.pull_moved.end(),
                         [](int moved) { return moved == 1; }));
  EXPECT_FALSE(disturbance_passed(DisturbanceKind::kPull6, plain.metrics).has_value());

  TrialSpec bump = spec;
  bump.disturbance.kind = DisturbanceKind::kBump;
  const TrialResult light = run_trial(bump);
  EXPECT_TRUE(same_bits(light, plain));
  EXPECT_EQ(light.metrics.bump_recovered, 1);
  EXPECT_EQ(disturbance_passed(DisturbanceKind::kBump, light.metrics), true);
  TrialSpec hard = bump;
  hard.disturbance.magnitude = 30.0;
  const TrialResult knocked = run_trial(hard);
  EXPECT_EQ(knocked.metrics.bump_recovered, 0);
  EXPECT_EQ(disturbance_passed(DisturbanceKind::kBump, knocked.metrics), false);

  // a stop during the bump's wait keeps the lift's outcome and leaves the bump without a result
  std::atomic<bool> stop{false};
  TrialOptions stopped;
  stopped.stop = &stop;
  stopped.observer = [&](const TrialCycle& c) {
    if (c.time > plain.metrics.simulated_time + 0.1) stop = true;
  };
  const TrialResult cut = run_trial(bump, stopped);
  EXPECT_TRUE(stop.load());
  EXPECT_EQ(cut.outcome, Outcome::kSuccess);
  EXPECT_EQ(cut.metrics.bump_recovered, -1);

  TrialSpec tilted = stick_spec(Approach::kTop, Strategy::kNonAdaptive, 0.03, 0.0, 1);
  tilted.disturbance = pull.disturbance;
  const TrialResult failed = run_trial(tilted);
  ASSERT_EQ(failed.outcome, Outcome::kFailure);
  EXPECT_TRUE(std::isnan(failed.metrics.pull_held_force[0]));
  tilted.disturbance = bump.disturbance;
  EXPECT_EQ(run_trial(tilted).metrics.bump_recovered, -1);
}

// A trial's named parameters act on its own world: the non-adaptive 2-finger grasp 20 mm off
// pushes the glue stick over the table before it closes, so the table's and the object's friction
// change how far it travels, and the object's mass how high the lift takes it. The same values
// given by name as the defaults change nothing, to the last bit.
TEST(Trial, NamedParametersChangeTheWorldOfTheTrial) {
  const TrialSpec base = stick_spec(Approach::kTop, Strategy::kNonAdaptive, 0.02, 0.0, 1);
  const TrialResult plain = run_trial(base);
  ASSERT_NE(plain.outcome, Outcome::kError) << plain.failure_reason;
  ASSERT_GT(plain.metrics.approach_displacement, 0.005) << "the grasp no longer pushes the stick";
  auto with = [&](std::vector<std::pair<std::string, double>> params) {
    TrialSpec s = base;
    s.params = std::move(params);
    return run_trial(s);
  };
  const TrialResult slippery_table = with({{"physics.table_friction", 0.1}});
  EXPECT_FALSE(same_bits(plain, slippery_table));
  EXPECT_GT(
      std::abs(slippery_table.metrics.approach_displacement - plain.metrics.approach_displacement),
      1e-3);
  const TrialResult slippery_object = with({{"object.friction", 0.3}});
  EXPECT_FALSE(same_bits(plain, slippery_object));
  const TrialResult heavy = with({{"object.mass", 0.3}});
  EXPECT_FALSE(same_bits(plain, heavy));
  EXPECT_NE(heavy.metrics.lift_height, plain.metrics.lift_height);
  EXPECT_TRUE(same_bits(plain, with({{"physics.table_friction", 0.5}, {"trial.hold_time", 1.0}})));
  // out of range or a criterion: refused before anything runs
  EXPECT_THROW(with({{"physics.table_friction", 2.0}}), ConfigError);
  EXPECT_THROW(with({{"trial.max_tilt", 0.1}}), ConfigError);
}

// a finger that meets the object while the hand still descends touched before the closing began:
// its contact time is negative (from the start of the closing), the others' positive
TEST(Trial, ContactsDuringTheApproachHaveNegativeTimes) {
  const int index = default_hand_model().form(2).fingers.at(1);
  const auto ix = static_cast<std::size_t>(index);
  const auto th = static_cast<std::size_t>(default_hand_model().thumb());
  // at +50 mm, beyond the 45 mm the plan absorbs, the stick stands under the index's pad
  const TrialResult early = run_trial(stick_spec(Approach::kTop, Strategy::kAdaptive, 0.05, 0, 1));
  ASSERT_NE(early.outcome, Outcome::kError) << early.failure_reason;
  EXPECT_EQ(early.metrics.first_contact_finger, index);
  EXPECT_LT(early.metrics.contact_time[ix], 0.0);
  EXPECT_GT(early.metrics.contact_time[ix], -1.0);  // within the approach's 1 s
  EXPECT_EQ(early.metrics.first_contact_time, early.metrics.contact_time[ix]);
  EXPECT_FALSE(early.metrics.contact_time[th] < 0.0);
  // only the pad touched it: the approach-clearance rule holds even here
  EXPECT_EQ(early.metrics.approach_strike, -1);
  // at the expected place nothing touches before the closing
  const TrialResult centred = run_trial(stick_spec(Approach::kTop, Strategy::kAdaptive, 0, 0, 1));
  EXPECT_GT(centred.metrics.first_contact_time, 0.0);
  EXPECT_GT(centred.metrics.contact_time[ix], 0.0);
  EXPECT_GT(centred.metrics.contact_time[th], 0.0);
}

TEST(Trial, BadInputIsRefusedBeforeAnythingRuns) {
  TrialSpec s;
  s.object = "teapot";
  EXPECT_THROW(run_trial(s), ConfigError);
  s = TrialSpec{};
  s.form = 4;
  EXPECT_THROW(run_trial(s), ConfigError);
  s = TrialSpec{};
  s.offset_x = 0.07;  // beyond half the 120 mm opening
  EXPECT_THROW(run_trial(s), ConfigError);
  s = TrialSpec{};
  s.params = {{"no_such_parameter", 1.0}};
  EXPECT_THROW(run_trial(s), ConfigError);
  s = TrialSpec{};
  s.params = {{"grasp_stiffness", -5.0}};
  EXPECT_THROW(run_trial(s), ConfigError);
  TrialOptions o;
  o.trace_csv = "/nonexistent-dir/trace.csv";
  EXPECT_THROW(run_trial(TrialSpec{}, o), ConfigError);
}

TEST(Trial, StopFlagEndsTheTrialAsAnError) {
  std::atomic<bool> stop{false};
  TrialOptions o;
  o.stop = &stop;
  int cycles = 0;
  o.observer = [&](const TrialCycle& c) {
    ++cycles;
    EXPECT_NE(c.scene, nullptr);
    EXPECT_NE(c.diagnostics, nullptr);
    if (c.time > 0.1) stop = true;
  };
  const TrialResult r = run_trial(TrialSpec{}, o);
  EXPECT_EQ(r.outcome, Outcome::kError);
  EXPECT_EQ(r.failure_reason, "stopped");
  EXPECT_GE(cycles, 100);
  EXPECT_LT(cycles, 110);
}

// A trial that ends once its outcome can no longer change (the object left alone, at rest, out of
// the hand's reach) has the outcome and failure reason of the whole script, and the metrics that
// decide them: adaptive 2-finger grasps of the glue stick that leave it standing (from the top at
// (0, 35) mm, missed, and at (45, 20) mm, touched and left; from the side at +50 mm) end early;
// one that holds it runs to the end.
TEST(Trial, EndsOnceDecidedWithTheOutcomeOfTheWholeScript) {
  struct Case {
    Approach approach;
    double x, y;
    std::uint64_t seed;
    bool ends_early;
  };
  const Case cases[] = {{Approach::kTop, 0.0, 0.035, 1U, true},
                        {Approach::kTop, 0.045, 0.020, 1U, true},
                        {Approach::kSide, 0.050, 0.0, 1U, true},
                        {Approach::kTop, 0.030, 0.0, 1U, false}};
  for (const Case& c : cases) {
    const TrialSpec spec = stick_spec(c.approach, Strategy::kAdaptive, c.x, c.y, c.seed);
    TrialOptions whole;
    whole.end_when_decided = false;
    const TrialResult full = run_trial(spec, whole);
    const TrialResult quick = run_trial(spec);
    const std::string what = std::to_string(c.x) + ", " + std::to_string(c.y);
    EXPECT_FALSE(full.metrics.ended_when_decided) << what;
    EXPECT_EQ(quick.metrics.ended_when_decided, c.ends_early) << what;
    EXPECT_EQ(quick.outcome, full.outcome) << what;
    EXPECT_EQ(quick.failure_reason, full.failure_reason) << what;
    if (!c.ends_early) {
      EXPECT_TRUE(same_bits(quick, full)) << what;
      continue;
    }
    EXPECT_EQ(quick.outcome, Outcome::kFailure) << what;
    EXPECT_LT(quick.metrics.simulated_time, full.metrics.simulated_time - 0.5) << what;
    EXPECT_NEAR(quick.metrics.lift_height, full.metrics.lift_height, 0.002) << what;
    EXPECT_EQ(quick.metrics.approach_displacement, full.metrics.approach_displacement) << what;
    EXPECT_NEAR(quick.metrics.final_tilt, full.metrics.final_tilt, 0.02) << what;
    EXPECT_NEAR(quick.metrics.grasp_tilt, full.metrics.grasp_tilt, 0.02) << what;
  }
}

// The arm lifts once the closing has come to rest (every finger of the form decided and still
// for 0.3 s)
// instead of waiting out the closing timeout; without the rest test it waits.
TEST(Trial, LiftsOnceTheClosingHasComeToRest) {
  const TrialSpec spec =
      stick_spec(Approach::kSide, Strategy::kNonAdaptive, -0.040, 0.010, 5803475431779060663U);
  TrialOptions wait;
  wait.rest_duration = 0.0;
  wait.end_when_decided = false;
  const TrialResult waited = run_trial(spec, wait);
  TrialOptions rest = wait;
  rest.rest_duration = TrialOptions{}.rest_duration;
  const TrialResult rested = run_trial(spec, rest);
  // settle 0.2 + approach 1 + the whole closing timeout 4 + lift 1 + hold 1
  EXPECT_NEAR(waited.metrics.simulated_time, 7.2, 0.01);
  EXPECT_LT(rested.metrics.simulated_time, 6.0);
  EXPECT_EQ(rested.outcome, waited.outcome);
}

}  // namespace
}  // namespace graspctl
