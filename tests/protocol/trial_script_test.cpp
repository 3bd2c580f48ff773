// The parts of the trial script that both backends run: the control cycle's order and its
// faults, the stage clock, the contact-time and grasp-force recorders.
#include "protocol/trial_script.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "protocol/trial_plan.hpp"
#include "tests/controller/property.hpp"
#include "tests/drivers/test_hand.hpp"

namespace graspctl {
namespace {

// a hand whose calls fail with a chosen status and fault code
class FailingHand final : public HandBackend {
 public:
  FailingHand(BackendStatus status, FaultCode code) : status_(status) { fault_.code = code; }
  const HandModel& model() const noexcept override { return default_hand_model(); }
  double cycle_period() const noexcept override { return 0.001; }
  BackendStatus read(HandState& out) noexcept override {
    out.finger_count = model().finger_count();
    return status_;
  }
  BackendStatus write(const TorqueCommand&) noexcept override { return status_; }
  BackendStatus wait_next_cycle() noexcept override { return status_; }
  FaultReport fault() const noexcept override { return fault_; }

 private:
  BackendStatus status_;
  FaultReport fault_;
};

struct Controlled {
  const HandModel& hand = default_hand_model();
  TrialPlan trial = plan_trial(TrialSpec{}, hand, ObjectCatalogue::default_catalogue());
  GraspController controller{hand, trial.plan, Strategy::kAdaptive, trial.params};
};

TEST(ControlCycle, ReadsStepsThenCommandsInThatOrder) {
  Controlled c;
  test::TestHand hand(c.hand);
  ControlCycle cycle(hand, c.controller);
  std::vector<double> seen_times;
  for (int n = 0; n < 20; ++n) {
    const bool ok = cycle.run([&](const HandState& s) { seen_times.push_back(s.time); },
                              // the command of this cycle has not gone out yet
                              [&] { EXPECT_EQ(hand.writes(), n); });
    ASSERT_TRUE(ok);
    EXPECT_EQ(hand.writes(), n + 1);
    EXPECT_EQ(cycle.state().time, seen_times.back());
  }
  for (std::size_t n = 0; n < seen_times.size(); ++n)
    EXPECT_NEAR(seen_times[n], 0.001 * static_cast<double>(n), 1e-12);
  EXPECT_TRUE(cycle.fault().empty());
  const TrialTiming t = cycle.timing(ControlCycle::Clock::now());
  EXPECT_GT(t.controller, 0.0);
  EXPECT_GE(t.physics, 0.0);
}

TEST(ControlCycle, ABlowUpEndsTheCycleWithItsReason) {
  Controlled c;
  test::TestHand hand(c.hand);
  hand.blow_up_at(5);
  ControlCycle cycle(hand, c.controller);
  int cycles = 0;
  while (cycle.run() && cycles < 100)
    ++cycles;
  EXPECT_EQ(cycles, 4);
  EXPECT_EQ(cycle.fault(), "blow_up");
}

TEST(FaultReason, NamesTheFaultElseTheStatus) {
  EXPECT_EQ(fault_reason(FailingHand(BackendStatus::kFault, FaultCode::kNumerical),
                         BackendStatus::kFault),
            "blow_up");
  EXPECT_EQ(
      fault_reason(FailingHand(BackendStatus::kFault, FaultCode::kBusError), BackendStatus::kFault),
      to_string(FaultCode::kBusError));
  EXPECT_EQ(
      fault_reason(FailingHand(BackendStatus::kTimeout, FaultCode::kNone), BackendStatus::kTimeout),
      "timeout");
  // the cycle reports the same, from whichever call failed first
  Controlled c;
  FailingHand stale(BackendStatus::kTimeout, FaultCode::kStaleState);
  ControlCycle cycle(stale, c.controller);
  EXPECT_FALSE(cycle.run());
  EXPECT_EQ(cycle.fault(), to_string(FaultCode::kStaleState));
}

TEST(StageClock, ElapsedCountsFromTheStagesEntry) {
  enum class S { kA, kB };
  StageClock<S> clock(S::kA);
  EXPECT_EQ(clock.stage(), S::kA);
  clock.enter(S::kB, 0.3);
  EXPECT_EQ(clock.stage(), S::kB);
  EXPECT_DOUBLE_EQ(clock.start(), 0.3);
  // 0.1 s of 1 ms cycles summed one by one falls short of 0.1 by rounding; the slack covers it
  double t = 0.3;
  for (int i = 0; i < 100; ++i)
    t += 0.001;
  EXPECT_GE(clock.elapsed(t), 0.1);
  EXPECT_LT(clock.elapsed(t), 0.1 + 1e-6);
}

TEST(ContactTimes, FirstTouchesCountAndTheEarliestIsFirst) {
  std::mt19937_64 rng(11);
  for (int c = 0; c < testing::property_cases(200); ++c) {
    ContactTimes times;
    std::array<double, kMaxFingers> first{kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen};
    int earliest = -1;
    std::uniform_int_distribution<int> finger(0, kMaxFingers - 1);
    std::uniform_real_distribution<double> when(-0.5, 2.0);
    const int touches = std::uniform_int_distribution<int>(0, 12)(rng);
    for (int k = 0; k < touches; ++k) {
      const int f = finger(rng);
      const double t = when(rng);
      times.touched(f, t);
      const auto fi = static_cast<std::size_t>(f);
      if (!std::isnan(first[fi])) continue;
      first[fi] = t;
      if (earliest < 0 || t < first[static_cast<std::size_t>(earliest)]) earliest = f;
    }
    EXPECT_EQ(times.first_finger(), earliest);
    const double origin = when(rng);
    TrialMetrics m;
    times.write(m, origin, true);
    EXPECT_EQ(m.first_contact_finger, earliest);
    for (std::size_t f = 0; f < first.size(); ++f) {
      EXPECT_EQ(times.seen(static_cast<int>(f)), !std::isnan(first[f]));
      if (std::isnan(first[f]))
        EXPECT_TRUE(std::isnan(m.contact_time[f]));
      else
        EXPECT_DOUBLE_EQ(m.contact_time[f], first[f] - origin);
    }
    if (earliest >= 0)
      EXPECT_DOUBLE_EQ(m.first_contact_time, first[static_cast<std::size_t>(earliest)] - origin);
    else
      EXPECT_TRUE(std::isnan(m.first_contact_time));
  }
}

TEST(ContactTimes, WithoutAnOriginOnlyTheFirstFingerIsWritten) {
  ContactTimes times;
  times.touched(3, 0.2);
  times.touched(1, 0.1);
  TrialMetrics m;
  times.write(m, 0.0, false);
  EXPECT_EQ(m.first_contact_finger, 1);
  EXPECT_TRUE(std::isnan(m.first_contact_time));
  EXPECT_TRUE(std::isnan(m.contact_time[1]));
}

TEST(ForceAverage, AveragesTheFormsFingersOnly) {
  const Controlled c;
  const GraspPlan& plan = c.trial.plan;  // form 2: the thumb and one finger
  ForceAverage average;
  EXPECT_TRUE(average.empty());
  std::vector<int> asked;
  for (int n = 1; n <= 4; ++n)
    average.add(plan, [&](int f) {
      asked.push_back(f);
      return static_cast<double>(n * (f + 1));
    });
  EXPECT_FALSE(average.empty());
  ASSERT_EQ(asked.size(), 4U * static_cast<std::size_t>(plan.form_size));
  for (int k = 0; k < plan.form_size; ++k) {
    const int f = plan.form[static_cast<std::size_t>(k)];
    EXPECT_DOUBLE_EQ(average.mean(f), 2.5 * (f + 1));  // (1 + 2 + 3 + 4) / 4
  }
}

}  // namespace
}  // namespace graspctl
