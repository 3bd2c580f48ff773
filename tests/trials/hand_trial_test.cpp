// Real-hand trials on the emulator backend (the CAN driver, the hand's protocol, the emulator
// serving a held simulated hand) with a scripted operator: the fingers close on the object, the
// verdict, note and operator land in the database through the runner, a stop answer stores
// nothing, an emergency stop mid-closing ends the trial as an error and leaves the emulated hand
// stopped and limp, and the misuses are refused.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "controller/errors.hpp"
#include "controller/grasp_controller.hpp"
#include "drivers/socketcan.hpp"
#include "protocol/data_files.hpp"
#include "sim/held_hand.hpp"
#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"
#include "trials/backend.hpp"
#include "trials/can_link.hpp"
#include "trials/hand_trial.hpp"
#include "trials/runner.hpp"

namespace graspctl {
namespace {

using test::rehearsal_campaign;
using test::TempDir;

// an operator who answers after a given number of polls and can press the emergency stop
class ScriptedGuide final : public TrialGuide {
 public:
  int place_delay = 30;    // polls before the object is placed
  int verdict_delay = 30;  // polls before the verdict
  GuideAnswer place_answer = GuideAnswer::kGo;
  GuideAnswer verdict_answer = GuideAnswer::kGo;
  Verdict give;
  std::atomic<bool>* estop = nullptr;  // pressed after this many closing cycles
  int estop_after = 200;

  int places = 0;
  int judges = 0;
  int place_polls = 0;
  int verdict_polls = 0;
  int closing_cycles = 0;
  bool grasped = false;
  double open_hold_error = 0.0;  // largest joint motion while waiting for the object [rad]
  TrialSpec placed_spec;
  TrialResult measured;

  void place(const TrialSpec& spec) override {
    ++places;
    placed_spec = spec;
  }
  GuideAnswer placed() noexcept override {
    return place_polls++ < place_delay ? GuideAnswer::kWait : place_answer;
  }
  void on_cycle(const TrialCycle& c) noexcept override {
    EXPECT_EQ(c.scene, nullptr);
    if (c.diagnostics->phase == GraspPhase::kGrasped) grasped = true;
    if (c.diagnostics->phase == GraspPhase::kOpen && places > 0) {
      if (!have_open_) {
        open_q_ = c.state->q;
        have_open_ = true;
      }
      open_hold_error = std::max(open_hold_error, (c.state->q - open_q_).cwiseAbs().maxCoeff());
    }
    if (c.stage == TrialStage::kClose && ++closing_cycles == estop_after && estop != nullptr)
      estop->store(true);
  }
  void judge(const TrialResult& m) override {
    ++judges;
    measured = m;
  }
  GuideAnswer verdict(Verdict& out) noexcept override {
    if (verdict_polls++ < verdict_delay) return GuideAnswer::kWait;
    out = give;
    return verdict_answer;
  }

 private:
  FingerMatrix open_q_ = FingerMatrix::Zero();
  bool have_open_ = false;
};

RealHandSetup fast(ScriptedGuide& guide) {
  RealHandSetup s;
  s.guide = &guide;
  s.real_time = false;  // the test need not wait for the wall clock
  return s;
}

TrialSpec glue_stick(double offset_x) {
  TrialSpec spec;
  spec.object = "glue_stick";
  spec.form = 2;
  spec.offset_x = offset_x;
  spec.seed = 3;
  return spec;
}

TEST(HandTrial, EmulatorFingersCloseOnTheObjectAndTheVerdictIsTheOperators) {
  ScriptedGuide guide;
  guide.give = {Outcome::kFailure, "slid_out", "it turned in the hand", "ana"};
  const TrialFunction run = trial_function("emulator", fast(guide));
  const TrialResult r = run(glue_stick(0.010));
  ASSERT_EQ(guide.places, 1);
  EXPECT_EQ(guide.placed_spec.offset_x, 0.010);
  EXPECT_EQ(guide.judges, 1);
  EXPECT_GT(guide.place_polls, guide.place_delay);
  // the hand held its open posture while the operator placed the object
  EXPECT_LT(guide.open_hold_error, 0.02);
  // the fingers closed on the object the emulated hand holds: both touched it, and squeezed
  EXPECT_TRUE(guide.grasped);
  const TrialMetrics& m = guide.measured.metrics;
  const FingerForm& form = default_hand_model().form(2);
  EXPECT_GE(m.first_contact_finger, 0);
  EXPECT_GT(m.first_contact_time, 0.0);
  for (int f : form.fingers) {
    const auto fi = static_cast<std::size_t>(f);
    EXPECT_TRUE(std::isfinite(m.contact_time[fi])) << "finger " << f;
    EXPECT_GE(m.contact_time[fi], m.first_contact_time) << "finger " << f;
    EXPECT_GT(m.grasp_force[fi], 0.05) << "finger " << f;
    EXPECT_LT(m.grasp_force[fi], 50.0) << "finger " << f;
  }
  // what needs the object's pose is not measured on a hand
  EXPECT_TRUE(std::isnan(m.approach_displacement));
  EXPECT_TRUE(std::isnan(m.lift_height));
  EXPECT_TRUE(std::isnan(m.hold_slip));
  // the result is the operator's verdict with the hand's metrics
  EXPECT_EQ(r.outcome, Outcome::kFailure);
  EXPECT_EQ(r.failure_reason, "slid_out");
  EXPECT_EQ(r.note, "it turned in the hand");
  EXPECT_EQ(r.judged_by, "ana");
  EXPECT_EQ(r.metrics.first_contact_finger, m.first_contact_finger);
  EXPECT_GT(r.metrics.simulated_time, m.simulated_time);  // the release came after the verdict
  std::printf("emulator, glue stick at 10 mm: first contact finger %d at %.3f s, forces",
              m.first_contact_finger, m.first_contact_time);
  for (int f : form.fingers)
    std::printf(" %.2f", m.grasp_force[static_cast<std::size_t>(f)]);
  std::printf(" N, %.2f s on the hand\n", r.metrics.simulated_time);
}

TEST(HandTrial, AClosingThatTimesOutIsStillJudged) {
  ScriptedGuide guide;
  guide.place_delay = 3;
  guide.verdict_delay = 3;
  guide.give = {Outcome::kFailure, "missed", "", "ana"};
  RealHandSetup setup = fast(guide);
  setup.trial.closing_timeout = 0.3;  // the fingers reach the stick only after about 0.7 s
  const TrialResult r = trial_function("emulator", setup)(glue_stick(0.0));
  EXPECT_EQ(guide.judges, 1);
  EXPECT_FALSE(guide.grasped);
  const TrialMetrics& m = guide.measured.metrics;
  EXPECT_EQ(m.first_contact_finger, -1);
  for (int f : default_hand_model().form(2).fingers) {
    EXPECT_TRUE(std::isnan(m.contact_time[static_cast<std::size_t>(f)]));
    EXPECT_GE(m.grasp_force[static_cast<std::size_t>(f)], 0.0);  // measured, if small
  }
  EXPECT_EQ(r.outcome, Outcome::kFailure);
  EXPECT_EQ(r.failure_reason, "missed");
  EXPECT_EQ(r.judged_by, "ana");
}

const std::string kEmulatorPlan = rehearsal_campaign();

struct CampaignDb {
  TempDir dir;
  std::filesystem::path path = dir / "hand.db";
  CampaignInfo info;
  CampaignDb() {
    const Campaign c = Campaign::from_toml(kEmulatorPlan, "rehearsal.toml");
    check_campaign(c);
    Database db = Database::open(path, Database::Mode::kCreate);
    TrialStore store(db);
    info = prepare_campaign(store, c, Revision::kResume).info;
  }
};

TEST(HandTrial, VerdictNoteAndOperatorLandInTheDatabaseThroughTheRunner) {
  CampaignDb f;
  ScriptedGuide guide;
  guide.place_delay = 5;
  guide.verdict_delay = 5;
  guide.give = {Outcome::kSuccess, "ignored on success", "held firmly", "bea"};
  RunOptions options;  // jobs 0: one worker for one hand
  const RunSummary s =
      run_campaign(f.path, f.info.id, trial_function("emulator", fast(guide)), options);
  EXPECT_EQ(s.ran, 2);
  EXPECT_EQ(s.remaining, 0);
  EXPECT_EQ(guide.places, 2);
  Database db = Database::open(f.path, Database::Mode::kReadOnly);
  const QueryResult q = run_readonly_sql(
      db,
      "SELECT outcome, failure_reason, note, judged_by, operator, first_contact_finger, "
      "approach_displacement_mm, offset_x_mm FROM trial_results ORDER BY position");
  ASSERT_EQ(q.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& row = q.rows[i];
    EXPECT_EQ(std::get<std::string>(row[0]), "success");
    EXPECT_TRUE(std::holds_alternative<std::nullptr_t>(row[1]));
    EXPECT_EQ(std::get<std::string>(row[2]), "held firmly");
    EXPECT_EQ(std::get<std::string>(row[3]), "bea");
    EXPECT_EQ(std::get<std::string>(row[4]), "ana");  // the campaign's operator
    EXPECT_TRUE(std::holds_alternative<std::int64_t>(row[5]));
    EXPECT_TRUE(std::holds_alternative<std::nullptr_t>(row[6]));  // NaN: not measured
  }
}

TEST(HandTrial, AStopAnswerStoresNothingAndStartsNoFurtherTrial) {
  for (const bool at_verdict : {false, true}) {
    CampaignDb f;
    ScriptedGuide guide;
    guide.place_delay = 3;
    guide.verdict_delay = 3;
    (at_verdict ? guide.verdict_answer : guide.place_answer) = GuideAnswer::kStop;
    const RunSummary s =
        run_campaign(f.path, f.info.id, trial_function("emulator", fast(guide)), RunOptions{});
    EXPECT_EQ(s.ran, 0) << "at verdict " << at_verdict;
    EXPECT_EQ(s.remaining, 2);
    EXPECT_TRUE(s.stopped);
    EXPECT_EQ(guide.places, 1);  // the second trial never began
    EXPECT_EQ(guide.judges, at_verdict ? 1 : 0);
    Database db = Database::open(f.path, Database::Mode::kReadOnly);
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM results"), 0);
  }
}

TEST(HandTrial, EmergencyStopMidClosingEndsAsErrorAndLeavesTheHandLimp) {
  sim::HeldHandSetup setup;
  setup.object = &ObjectCatalogue::default_catalogue().get("glue_stick");
  setup.offset_x = 0.010;
  sim::HeldHand held(setup);
  CanLink link(held.backend(), CanLinkConfig{});
  std::atomic<bool> estop{false};
  ScriptedGuide guide;
  guide.place_delay = 5;
  guide.estop = &estop;
  guide.estop_after = 150;  // 0.15 s into the closing, before the fingers hold the stick
  HandTrialOptions options;
  options.emergency_stop = &estop;
  const TrialResult r = run_hand_trial(glue_stick(0.010), link.driver(), guide, options);
  EXPECT_EQ(r.outcome, Outcome::kError);
  EXPECT_EQ(r.failure_reason, "emergency_stop");
  EXPECT_TRUE(r.judged_by.empty());
  EXPECT_EQ(guide.judges, 0);
  EXPECT_EQ(guide.closing_cycles, guide.estop_after);
  EXPECT_EQ(link.driver().fault().code, FaultCode::kEmergencyStop);
  // the hand says it is stopped (its status frames reach the driver)
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (link.driver().hand_mode() != can::HandMode::kEstop &&
         std::chrono::steady_clock::now() < deadline) {
    link.driver().drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(link.driver().hand_mode(), can::HandMode::kEstop);
  // commands after the stop move nothing: the hand cycles with its motors off
  TorqueCommand push;
  push.finger_count = default_hand_model().finger_count();
  push.tau.setConstant(0.2);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NE(link.driver().write(push), BackendStatus::kOk);
    link.driver().wait_next_cycle();
  }
  link.stop_emulator();
  EXPECT_EQ(link.emulator().counters().stops, 1u);
  EXPECT_TRUE(held.backend().applied_torque().isZero());
}

TEST(HandTrial, AnEmergencyStopStillOnRefusesTheNextTrial) {
  ScriptedGuide guide;
  std::atomic<bool> estop{true};
  RealHandSetup s = fast(guide);
  s.trial.emergency_stop = &estop;
  const TrialFunction run = trial_function("emulator", s);
  EXPECT_THROW(run(glue_stick(0.0)), Error);
  EXPECT_EQ(guide.places, 0);
}

TEST(HandTrial, MisusesAreRefused) {
  ScriptedGuide guide;
  // a real hand needs an operator
  EXPECT_THROW(trial_function("emulator"), ConfigError);
  EXPECT_THROW(trial_function("can:vcan0"), ConfigError);
  EXPECT_THROW(trial_function("usb", fast(guide)), ConfigError);
  // an interface that does not exist
  EXPECT_THROW(trial_function("can:nosuchcan7", fast(guide)), can::CanError);
  // a real hand is one hand: more workers are refused
  CampaignDb f;
  RunOptions options;
  options.jobs = 2;
  EXPECT_THROW(run_campaign(f.path, f.info.id, trial_function("emulator", fast(guide)), options),
               ConfigError);
  EXPECT_EQ(guide.places, 0);
  // bad input before the hand moves
  const TrialFunction run = trial_function("emulator", fast(guide));
  TrialSpec bad = glue_stick(0.0);
  bad.object = "anvil";
  EXPECT_THROW(run(bad), ConfigError);
  bad = glue_stick(0.5);
  EXPECT_THROW(run(bad), ConfigError);
  bad = glue_stick(0.0);
  bad.params = {{"grasp_stiffness", -1.0}};
  EXPECT_THROW(run(bad), ConfigError);
  // a hand honours the controller's parameters only: the world's are refused, not ignored
  bad.params = {{"controller.closing_speed", 0.05}, {"physics.table_friction", 0.3}};
  try {
    run(bad);
    ADD_FAILURE() << "a world parameter was taken on a hand";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("physics.table_friction cannot be honoured on a hand"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(guide.places, 0);
  // the sim path is unchanged for its callers
  EXPECT_NO_THROW(trial_function("sim"));
  // is_real_hand tells the backends apart
  EXPECT_TRUE(is_real_hand("emulator"));
  EXPECT_TRUE(is_real_hand("can:can0"));
  EXPECT_FALSE(is_real_hand("sim"));
}

}  // namespace
}  // namespace graspctl
