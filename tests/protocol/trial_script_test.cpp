// The parts of the trial script that both backends run: the control cycle's order and its
// faults, the script's stages and the outcome, the contact-time and grasp-force recorders.
#include "protocol/trial_script.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "controller/hand_model.hpp"
#include "protocol/control_cycle.hpp"
#include "protocol/data_files.hpp"
#include "protocol/metric_recorders.hpp"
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
  while (cycle.run([](const HandState&) {}, [] {}) && cycles < 100)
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
  EXPECT_FALSE(cycle.run([](const HandState&) {}, [] {}));
  EXPECT_EQ(cycle.fault(), to_string(FaultCode::kStaleState));
}

// A trial whose hooks answer from chosen times, on a test hand, recording what the script did.
class ScriptedTestTrial final : public ScriptedTrial {
 public:
  struct Answers {
    double approach = 0.3;       // the approach is done after this long [s]
    double closing_rest = 1e9;   // a closing that has not grasped rests after this long [s]
    double lift = 0.5;           // the lift is done after this long [s]
    double stop_approach = 1e9;  // the approach stops the trial after this long [s]
    double decided_after = 1e9;  // the outcome is decided from this time on [s]
  };
  struct Entry {
    TrialStage stage;
    double time;
    GraspPhase phase;  // the controller's, when the stage was entered
  };

  ScriptedTestTrial(Controlled& c, const Answers& answers, const ScriptTimes& times)
      : hand_(c.hand),
        controller_(c.controller),
        cycle_(hand_, c.controller),
        answers_(answers),
        script_(cycle_, c.controller, times, hand_.cycle_period()) {}

  bool run() { return script_.run(*this); }
  bool cycle() override {
    if (!cycle_.run([](const HandState&) {}, [] {})) return false;
    t_ += hand_.cycle_period();
    ++cycles_;
    return true;
  }
  double time() const noexcept override { return t_; }
  void after_cycle() override {
    phase_ = controller_.phase();
    // the controller reports its closing from the first cycle after the script started it
    if (script_.stage() == TrialStage::kClose && std::isnan(closing_started_at_))
      closing_started_at_ = controller_.diagnostics().closing_time;
  }
  void entered(TrialStage stage) override { entries_.push_back({stage, t_, phase_}); }
  bool approached(double in_stage, bool& stop) override {
    stop = in_stage >= answers_.stop_approach;
    return !stop && in_stage >= answers_.approach;
  }
  bool closing_at_rest(double in_stage) override { return in_stage >= answers_.closing_rest; }
  bool lifted(double in_stage) override { return in_stage >= answers_.lift; }
  bool decided() override { return t_ >= answers_.decided_after; }

  const std::vector<Entry>& entries() const { return entries_; }
  int cycles() const { return cycles_; }
  double closing_started_at() const { return closing_started_at_; }
  const TrialScript& script() const { return script_; }
  test::TestHand& hand() { return hand_; }

 private:
  test::TestHand hand_;
  GraspController& controller_;
  ControlCycle cycle_;
  Answers answers_;
  TrialScript script_;
  double t_ = 0.0;
  int cycles_ = 0;
  GraspPhase phase_ = GraspPhase::kOpen;
  std::vector<Entry> entries_;
  double closing_started_at_ = kNotSeen;
};

TEST(TrialScript, RunsEveryStageForItsTimeInOrder) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> span(0.0, 0.4);
  for (int c = 0; c < testing::property_cases(40); ++c) {
    Controlled controlled;
    ScriptedTestTrial::Answers answers;
    answers.approach = span(rng);
    answers.lift = span(rng);
    answers.closing_rest = std::bernoulli_distribution(0.5)(rng) ? span(rng) : 1e9;
    const ScriptTimes times{span(rng), span(rng), span(rng), span(rng)};
    ScriptedTestTrial trial(controlled, answers, times);
    EXPECT_FALSE(trial.run());
    const auto& e = trial.entries();
    ASSERT_GE(e.size(), 4U);
    EXPECT_EQ(e[0].stage, TrialStage::kApproach);
    EXPECT_EQ(e[1].stage, TrialStage::kClose);
    // each stage lasts its time to the cycle (the slack of 1 ns absorbs the sums' rounding)
    const double dt = 0.001 + 1e-9;
    EXPECT_NEAR(e[0].time, times.settle, dt);
    EXPECT_NEAR(e[1].time - e[0].time, answers.approach, dt);
    // the closing starts with the cycle after the approach's last
    EXPECT_NEAR(trial.closing_started_at(), e[1].time, 1e-9);
    std::size_t lift = 2;
    if (e[2].stage == TrialStage::kSqueeze) {
      // only a grasp squeezes, for the squeeze's time
      EXPECT_EQ(e[2].phase, GraspPhase::kGrasped);
      ASSERT_EQ(e.size(), 5U);
      EXPECT_NEAR(e[3].time - e[2].time, times.squeeze, dt);
      lift = 3;
    } else {
      // a closing that did not grasp ends at its rest or its timeout, whichever comes first
      EXPECT_NE(e[2].phase, GraspPhase::kGrasped);
      EXPECT_NEAR(e[2].time - e[1].time, std::min(answers.closing_rest, times.closing_timeout), dt);
      ASSERT_EQ(e.size(), 4U);
    }
    EXPECT_EQ(e[lift].stage, TrialStage::kLift);
    EXPECT_EQ(e[lift + 1].stage, TrialStage::kHold);
    EXPECT_NEAR(e[lift + 1].time - e[lift].time, answers.lift, dt);
    EXPECT_EQ(trial.script().stage(), TrialStage::kHold);
    EXPECT_NEAR(trial.time() - e[lift + 1].time, times.hold, dt);
    EXPECT_DOUBLE_EQ(trial.script().start(), e[lift + 1].time);
  }
}

TEST(TrialScript, AStopInTheApproachEndsTheTrialBeforeTheClosing) {
  Controlled controlled;
  ScriptedTestTrial::Answers answers;
  answers.approach = 1.0;
  answers.stop_approach = 0.1;
  ScriptedTestTrial trial(controlled, answers, ScriptTimes{});
  EXPECT_FALSE(trial.run());
  ASSERT_EQ(trial.entries().size(), 1U);
  EXPECT_EQ(trial.script().stage(), TrialStage::kApproach);
  EXPECT_TRUE(std::isnan(trial.closing_started_at()));
  EXPECT_NEAR(trial.time(), 0.2 + 0.1, 0.0011);
}

TEST(TrialScript, ADecidedOutcomeEndsTheTrialEarly) {
  Controlled controlled;
  ScriptedTestTrial::Answers answers;
  answers.decided_after = 0.7;
  ScriptedTestTrial trial(controlled, answers, ScriptTimes{});
  EXPECT_TRUE(trial.run());
  EXPECT_EQ(trial.cycles(), 700);
}

TEST(TrialScript, AFailingCycleEndsTheTrial) {
  Controlled controlled;
  ScriptedTestTrial::Answers answers;
  ScriptedTestTrial trial(controlled, answers, ScriptTimes{});
  trial.hand().blow_up_at(250);
  EXPECT_FALSE(trial.run());
  EXPECT_EQ(trial.cycles(), 249);
  EXPECT_EQ(trial.script().stage(), TrialStage::kApproach);
}

TEST(ClassifyOutcome, AnErrorWinsElseTheJudgedOutcomeWithItsReason) {
  TrialResult r;
  classify_outcome(r, "stopped", Outcome::kSuccess, "");
  EXPECT_EQ(r.outcome, Outcome::kError);
  EXPECT_EQ(r.failure_reason, "stopped");
  classify_outcome(r, "", Outcome::kSuccess, "tipped");
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_EQ(r.failure_reason, "");
  classify_outcome(r, "", Outcome::kFailure, "tipped");
  EXPECT_EQ(r.outcome, Outcome::kFailure);
  EXPECT_EQ(r.failure_reason, "tipped");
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
    const double origin = when(rng);
    TrialMetrics m;
    times.write(m, origin, true);
    EXPECT_EQ(m.first_contact_finger, earliest);
    for (std::size_t f = 0; f < first.size(); ++f) {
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
