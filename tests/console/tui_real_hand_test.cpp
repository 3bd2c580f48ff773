// The console's real-hand mode without a terminal: the guide's polls, the verdict form, and the
// whole console on an in-memory canvas against a scripted trial that talks to the guide the way
// run_hand_trial does (place, poll placed, judge, poll verdict, the emergency-stop flag read every
// cycle).
#include <gtest/gtest.h>

#include <chrono>
#include <clocale>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "console/tui/app.hpp"
#include "console/tui/guide.hpp"
#include "console/tui/verdict_form.hpp"
#include "controller/errors.hpp"
#include "tests/support/process.hpp"

namespace graspctl::tui {
namespace {

using namespace std::chrono_literals;

class Utf8 : public ::testing::Environment {
 public:
  void SetUp() override { ASSERT_NE(std::setlocale(LC_ALL, "C.UTF-8"), nullptr); }
};
const auto* const kUtf8 = ::testing::AddGlobalTestEnvironment(new Utf8);

// polls pred every millisecond until it holds or 10 s have passed
template <typename Pred>
bool eventually(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

TEST(ConsoleGuide, PlacementWaitsForTheConfirmationOfItsOwnRequest) {
  ConsoleGuide g;
  EXPECT_EQ(g.stage(), GuideStage::kIdle);
  TrialSpec spec;
  spec.offset_x = 0.02;
  g.place(spec);
  ASSERT_EQ(g.stage(), GuideStage::kPlace);
  const std::uint64_t n = g.number();
  EXPECT_DOUBLE_EQ(g.request().spec.offset_x, 0.02);
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(g.placed(), GuideAnswer::kWait);
  g.confirm_placed(n + 1);  // an answer to another request is ignored
  EXPECT_EQ(g.placed(), GuideAnswer::kWait);
  g.confirm_placed(n);
  EXPECT_EQ(g.placed(), GuideAnswer::kGo);
  EXPECT_EQ(g.stage(), GuideStage::kIdle);
  // one confirmation is one go
  EXPECT_EQ(g.placed(), GuideAnswer::kWait);
  g.confirm_placed(n);  // too late: the guide no longer waits
  EXPECT_EQ(g.placed(), GuideAnswer::kWait);
}

TEST(ConsoleGuide, VerdictIsTakenOnceAndOnlyForTheJudgeRequest) {
  ConsoleGuide g;
  g.place(TrialSpec{});
  const std::uint64_t placement = g.number();
  g.give_verdict(placement, Verdict{Outcome::kSuccess, "", "early", "x"});  // not judging yet
  TrialResult measured;
  measured.metrics.first_contact_finger = 1;
  g.judge(measured);
  ASSERT_EQ(g.stage(), GuideStage::kJudge);
  EXPECT_EQ(g.request().measured.metrics.first_contact_finger, 1);
  Verdict v;
  EXPECT_EQ(g.verdict(v), GuideAnswer::kWait);
  g.give_verdict(g.number(), Verdict{Outcome::kFailure, "slid_out", "a note", "ana"});
  ASSERT_EQ(g.verdict(v), GuideAnswer::kGo);
  EXPECT_EQ(v.outcome, Outcome::kFailure);
  EXPECT_EQ(v.reason, "slid_out");
  EXPECT_EQ(v.note, "a note");
  EXPECT_EQ(v.operator_name, "ana");
  Verdict again;
  EXPECT_EQ(g.verdict(again), GuideAnswer::kWait);
}

TEST(ConsoleGuide, StopEndsAWaitingPlacementAbandonAWaitingVerdictTooResetClearsBoth) {
  ConsoleGuide g;
  g.place(TrialSpec{});
  g.stop();
  EXPECT_EQ(g.placed(), GuideAnswer::kStop);
  g.judge(TrialResult{});
  Verdict v;
  // a trial that has closed its fingers still waits for its verdict after a stop
  EXPECT_EQ(g.verdict(v), GuideAnswer::kWait);
  g.abandon();
  EXPECT_EQ(g.verdict(v), GuideAnswer::kStop);
  g.reset();
  EXPECT_EQ(g.stage(), GuideStage::kIdle);
  g.place(TrialSpec{});
  EXPECT_EQ(g.placed(), GuideAnswer::kWait);
  EXPECT_FALSE(g.last_cycle().valid);
}

TEST(ConsoleGuide, CyclesAreCopiedWhileTheScreenReadsThem) {
  // the trial thread's cycles against a screen that copies them now and then: every copy is one
  // whole cycle (a cycle that finds the screen copying is skipped, never waited for)
  ConsoleGuide g;
  std::atomic<bool> done{false};
  std::atomic<int> copies{0};
  std::thread trial([&] {
    HandState s;
    // at least 20,000 cycles, and on until the screen has copied one (on a busy machine the
    // screen's thread may not run at all during the first 20,000)
    for (int i = 1; i <= 20000 || (copies.load() == 0 && i < 100'000'000); ++i) {
      s.time = i;
      s.sequence = static_cast<std::uint32_t>(i);
      s.q.setConstant(i);
      TrialCycle c;
      c.time = i;
      c.state = &s;
      g.on_cycle(c);
    }
    done = true;
  });
  while (!done) {
    std::this_thread::sleep_for(50us);
    const GuideCycle c = g.last_cycle();
    if (!c.valid) continue;
    ++copies;
    ASSERT_EQ(c.state.time, c.time);
    ASSERT_EQ(c.state.q(2, 4), c.time);
    ASSERT_EQ(c.state.sequence, static_cast<std::uint32_t>(c.time));
  }
  trial.join();
  EXPECT_GT(copies, 0);
  // nobody copying: the cycle is kept
  HandState s;
  TrialCycle c;
  c.time = 1e6;
  c.state = &s;
  g.on_cycle(c);
  EXPECT_EQ(g.last_cycle().time, 1e6);
}

TEST(VerdictForm, AsksForAnOutcomeAndAReasonUnlessItIsASuccess) {
  VerdictForm f(3, TrialSpec{}, TrialResult{});
  EXPECT_THROW(f.handle(Key::of(Key::Kind::kEnter)), ConfigError);  // no outcome yet
  f.handle(Key::character(U'f'));
  EXPECT_EQ(f.outcome(), Outcome::kFailure);
  EXPECT_THROW(f.handle(Key::of(Key::Kind::kEnter)), ConfigError);  // a failure needs a reason
  f.handle(Key::of(Key::Kind::kDown));
  ASSERT_EQ(f.field(), VerdictForm::Field::kReason);
  f.handle(Key::of(Key::Kind::kRight));
  EXPECT_EQ(f.verdict("op").reason, reason_words(Outcome::kFailure).front());
  f.handle(Key::of(Key::Kind::kLeft));
  EXPECT_EQ(f.verdict("op").reason, reason_words(Outcome::kFailure).back());
  // typed: a word of its own
  for (int i = 0; i < 40; ++i)
    f.handle(Key::of(Key::Kind::kBackspace));
  for (const char32_t c : std::u32string(U"fell over"))
    f.handle(Key::character(c));
  EXPECT_THROW(f.handle(Key::of(Key::Kind::kEnter)), ConfigError);  // one word only
  for (int i = 0; i < 5; ++i)
    f.handle(Key::of(Key::Kind::kBackspace));
  for (const char32_t c : std::u32string(U"_over"))
    f.handle(Key::character(c));
  f.handle(Key::of(Key::Kind::kDown));
  ASSERT_EQ(f.field(), VerdictForm::Field::kNote);
  for (const char32_t c : std::u32string(U"touched the rim, fell"))
    f.handle(Key::character(c));
  ASSERT_TRUE(f.handle(Key::of(Key::Kind::kEnter)));
  const Verdict v = f.verdict("ana");
  EXPECT_EQ(v.outcome, Outcome::kFailure);
  EXPECT_EQ(v.reason, "fell_over");
  EXPECT_EQ(v.note, "touched the rim, fell");
  EXPECT_EQ(v.operator_name, "ana");
  EXPECT_EQ(v.manual_disturbance, -1);  // a failure has no grasp to bump or pull
  // a success has no reason: the field is skipped and the verdict has none; the operator judges
  // a manual bump or pull of the held grasp instead
  f.handle(Key::of(Key::Kind::kUp));
  f.handle(Key::of(Key::Kind::kUp));
  ASSERT_EQ(f.field(), VerdictForm::Field::kOutcome);
  f.handle(Key::character(U's'));
  f.handle(Key::of(Key::Kind::kDown));
  ASSERT_EQ(f.field(), VerdictForm::Field::kDisturbance);
  EXPECT_EQ(f.verdict("ana").manual_disturbance, -1);  // not tried until the operator says so
  f.handle(Key::character(U'h'));
  EXPECT_EQ(f.verdict("ana").manual_disturbance, 1);
  f.handle(Key::of(Key::Kind::kRight));
  EXPECT_EQ(f.verdict("ana").manual_disturbance, 0);
  f.handle(Key::of(Key::Kind::kRight));
  EXPECT_EQ(f.verdict("ana").manual_disturbance, -1);
  f.handle(Key::character(U'l'));
  f.handle(Key::of(Key::Kind::kDown));
  EXPECT_EQ(f.field(), VerdictForm::Field::kNote);
  ASSERT_TRUE(f.handle(Key::of(Key::Kind::kEnter)));
  EXPECT_EQ(f.verdict("ana").reason, "");
  EXPECT_EQ(f.verdict("ana").note, "touched the rim, fell");
  EXPECT_EQ(f.verdict("ana").manual_disturbance, 0);
  // back to a failure, the judgement goes: there was no grasp to test
  f.handle(Key::of(Key::Kind::kUp));
  f.handle(Key::of(Key::Kind::kUp));
  ASSERT_EQ(f.field(), VerdictForm::Field::kOutcome);
  f.handle(Key::character(U'f'));
  f.handle(Key::of(Key::Kind::kDown));
  ASSERT_EQ(f.field(), VerdictForm::Field::kReason);
  f.handle(Key::of(Key::Kind::kRight));
  EXPECT_EQ(f.verdict("ana").manual_disturbance, -1);
  f.handle(Key::of(Key::Kind::kDown));
  EXPECT_EQ(f.field(), VerdictForm::Field::kNote);  // the bump or pull's field is skipped
}

TEST(VerdictForm, RandomKeysNeverLeaveAnInvalidVerdict) {
  // whatever the keys, a verdict that the form hands out has an outcome and, unless it is a
  // success, a one-word reason and no judgement of a bump or pull
  std::mt19937 rng(20261213);
  const std::vector<Key> keys{
      Key::of(Key::Kind::kUp),        Key::of(Key::Kind::kDown),  Key::of(Key::Kind::kLeft),
      Key::of(Key::Kind::kRight),     Key::of(Key::Kind::kTab),   Key::of(Key::Kind::kBackTab),
      Key::of(Key::Kind::kBackspace), Key::of(Key::Kind::kEnter), Key::character(U's'),
      Key::character(U'f'),           Key::character(U'e'),       Key::character(U' '),
      Key::character(U'x'),           Key::character(U'_'),       Key::character(U'é'),
      Key::character(U'h'),           Key::character(U'l'),       Key::character(U'n')};
  int successes = 0;
  int others = 0;
  for (int round = 0; round < 200; ++round) {
    VerdictForm f(1, TrialSpec{}, TrialResult{});
    for (int i = 0; i < 60; ++i) {
      bool submitted = false;
      try {
        submitted = f.handle(keys[rng() % keys.size()]);
      } catch (const ConfigError&) {
        continue;
      }
      if (!submitted) continue;
      const Verdict v = f.verdict("op");
      if (v.outcome == Outcome::kSuccess) {
        ++successes;
        EXPECT_TRUE(v.reason.empty());
      } else {
        ++others;
        EXPECT_EQ(v.manual_disturbance, -1);
        ASSERT_FALSE(v.reason.empty());
        EXPECT_EQ(v.reason.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"),
                  std::string::npos)
            << v.reason;
      }
    }
  }
  // the keys did reach submitted verdicts of both kinds
  EXPECT_GT(successes, 0);
  EXPECT_GT(others, 0);
}

// the console's database: one campaign to run
class OneCampaign final : public DataSource {
 public:
  std::vector<CampaignInfo> campaigns() override {
    return {CampaignInfo{"bench", "hand on the bench", "emulator", 0, 5, {}, {}}};
  }
  std::vector<SuccessMap> maps(const std::string&) override {
    return {SuccessMap{"glue_stick", 2, "top", 5.0, {MapCell{0, 0, 1, 1, 1, 1}}}};
  }
  Table trials(const std::string& campaign) override {
    return Table{{"campaign", "outcome"}, {{campaign, "success"}}};
  }
};

// what the scripted trial saw
struct HandLog {
  std::mutex mutex;
  std::string ended;  // "verdict", "stopped", "emergency_stop"
  std::optional<Verdict> verdict;
  int runs = 0;
};

// one real-hand trial, as run_hand_trial drives the guide: the emergency-stop flag first in every
// cycle of 1 ms, then the poll of the stage it is in
CampaignRunFn scripted_hand(HandLog& log) {
  return [&log](const RunRequest&, const RunContext& ctx) {
    RunProgress p;
    p.campaign = "bench";
    p.total = 5;
    p.real_hand = true;
    ctx.progress(p);
    TrialSpec spec;
    spec.offset_x = 0.02;
    spec.offset_y = -0.005;
    std::string ended;
    Verdict v;
    enum { kPlace, kJudge } stage = kPlace;
    ctx.guide.place(spec);
    for (;;) {
      std::this_thread::sleep_for(1ms);
      if (ctx.emergency_stop.load()) {
        ended = "emergency_stop";
        break;
      }
      const GuideAnswer a = stage == kPlace ? ctx.guide.placed() : ctx.guide.verdict(v);
      if (a == GuideAnswer::kStop) {
        ended = "stopped";
        break;
      }
      if (a == GuideAnswer::kGo && stage == kPlace) {
        stage = kJudge;
        TrialResult measured;
        measured.spec = spec;
        ctx.guide.judge(measured);
      } else if (a == GuideAnswer::kGo) {
        ended = "verdict";
        break;
      }
    }
    const std::lock_guard lock(log.mutex);
    log.ended = ended;
    ++log.runs;
    if (ended == "verdict") log.verdict = v;
  };
}

class RealHandApp : public ::testing::Test {
 protected:
  void SetUp() override {
    AppConfig config;
    config.db_label = "bench.db";
    config.data = [] { return std::make_unique<OneCampaign>(); };
    config.run = scripted_hand(hand_);
    config.poll = 20ms;
    config.operator_name = "tester";
    app_ = std::make_unique<App>(std::move(config), log_);
    ASSERT_TRUE(eventually([&] { return app_->db().campaigns.get()->loaded; }));
    app_->draw(canvas_);
  }
  std::string screen() {
    app_->draw(canvas_);
    return canvas_.text();
  }
  void key(Key k) { app_->handle(k); }
  void type(const std::u32string& text) {
    for (const char32_t c : text)
      key(Key::character(c));
  }
  // r on the campaign, then the guide asks for the object
  void start_trial() {
    const int runs = hand_runs();
    key(Key::character(U'1'));
    key(Key::character(U'r'));
    ASSERT_TRUE(eventually([&] { return app_->runner().guide().stage() == GuideStage::kPlace; }))
        << screen();
    screen();  // the console follows the guide when it draws
    ASSERT_EQ(runs, hand_runs());
  }
  int hand_runs() {
    const std::lock_guard lock(hand_.mutex);
    return hand_.runs;
  }
  std::string hand_ended() {
    const std::lock_guard lock(hand_.mutex);
    return hand_.ended;
  }
  // F12, then the scripted trial ends by the emergency stop and the banner shows until Enter
  void expect_emergency_stop_works() {
    const int runs = hand_runs();
    key(Key::of(Key::Kind::kF12));
    EXPECT_TRUE(app_->runner().emergency());
    EXPECT_TRUE(app_->emergency_banner());
    ASSERT_TRUE(eventually([&] { return hand_runs() == runs + 1; }));
    EXPECT_EQ(hand_ended(), "emergency_stop");
    ASSERT_TRUE(eventually([&] { return !app_->runner().running(); }));
    EXPECT_NE(screen().find("EMERGENCY STOP (F12)"), std::string::npos) << canvas_.text();
    // only Enter acknowledges it
    key(Key::character(U'x'));
    key(Key::of(Key::Kind::kEscape));
    EXPECT_TRUE(app_->emergency_banner());
    key(Key::of(Key::Kind::kEnter));
    EXPECT_FALSE(app_->emergency_banner());
    EXPECT_EQ(screen().find("EMERGENCY STOP (F12)"), std::string::npos) << canvas_.text();
  }

  test::TempDir dir_;
  Log log_{dir_ / "console.log"};
  HandLog hand_;
  std::unique_ptr<App> app_;
  TextCanvas canvas_{30, 100};
};

TEST_F(RealHandApp, GuideShowsThePlacementRunsOnEnterAndStoresTheVerdict) {
  start_trial();
  EXPECT_EQ(app_->current(), App::kLive);
  std::string s = screen();
  EXPECT_NE(s.find("PLACE THE OBJECT"), std::string::npos) << s;
  EXPECT_NE(s.find("x +20 mm, y -5 mm"), std::string::npos) << s;
  EXPECT_NE(s.find("●"), std::string::npos) << s;
  EXPECT_NE(canvas_.line(0).find("operator tester"), std::string::npos) << s;
  key(Key::of(Key::Kind::kEnter));
  ASSERT_TRUE(eventually([&] { return app_->runner().guide().stage() == GuideStage::kJudge; }));
  s = screen();
  ASSERT_NE(s.find("Judge the trial"), std::string::npos) << s;
  // the form takes the keys: Tab moves between its fields, not between panes
  key(Key::of(Key::Kind::kEnter));
  EXPECT_NE(screen().find("choose an outcome"), std::string::npos) << canvas_.text();
  key(Key::character(U'f'));
  key(Key::of(Key::Kind::kTab));
  key(Key::of(Key::Kind::kRight));
  key(Key::of(Key::Kind::kTab));
  type(U"2 tries");
  EXPECT_EQ(app_->current(), App::kLive);
  // Esc hides the form, Enter in the live pane brings it back as it was
  key(Key::of(Key::Kind::kEscape));
  EXPECT_EQ(screen().find("Judge the trial"), std::string::npos) << canvas_.text();
  key(Key::of(Key::Kind::kEnter));
  EXPECT_NE(screen().find("2 tries_"), std::string::npos) << canvas_.text();
  key(Key::of(Key::Kind::kEnter));
  ASSERT_TRUE(eventually([&] { return hand_runs() == 1; }));
  const std::lock_guard lock(hand_.mutex);
  EXPECT_EQ(hand_.ended, "verdict");
  ASSERT_TRUE(hand_.verdict.has_value());
  EXPECT_EQ(hand_.verdict->outcome, Outcome::kFailure);
  EXPECT_EQ(hand_.verdict->reason, reason_words(Outcome::kFailure).front());
  EXPECT_EQ(hand_.verdict->note, "2 tries");
  EXPECT_EQ(hand_.verdict->operator_name, "tester");
}

TEST_F(RealHandApp, StopWhileTheObjectIsPlacedEndsTheTrialUnjudged) {
  start_trial();
  key(Key::character(U's'));
  ASSERT_TRUE(eventually([&] { return hand_runs() == 1; }));
  EXPECT_EQ(hand_ended(), "stopped");
  EXPECT_FALSE(app_->runner().emergency());
}

TEST_F(RealHandApp, EmergencyStopWorksInEveryMode) {
  // nothing running
  key(Key::of(Key::Kind::kF12));
  EXPECT_NE(screen().find("Nothing was running."), std::string::npos) << canvas_.text();
  // a screen too small for the console still shows it
  TextCanvas tiny(6, 40);
  app_->draw(tiny);
  EXPECT_NE(tiny.text().find("EMERGENCY STOP"), std::string::npos) << tiny.text();
  key(Key::of(Key::Kind::kEnter));
  app_->draw(tiny);
  EXPECT_EQ(tiny.text().find("EMERGENCY STOP"), std::string::npos) << tiny.text();
  screen();  // the terminal large again: keys act again
  // every pane
  for (const char32_t pane : {U'1', U'2', U'3', U'4'}) {
    start_trial();
    key(Key::character(pane));
    expect_emergency_stop_works();
  }
  // the help screen
  start_trial();
  key(Key::of(Key::Kind::kF1));
  expect_emergency_stop_works();
  key(Key::character(U'x'));
  // a prompt being typed (the emergency stop is no character, so it cannot be typed)
  start_trial();
  key(Key::character(U'1'));
  key(Key::character(U'/'));
  type(U"ben");
  expect_emergency_stop_works();
  EXPECT_NE(screen().find("Filter: ben_"), std::string::npos) << canvas_.text();
  key(Key::of(Key::Kind::kEscape));
  // the quit dialog
  start_trial();
  key(Key::character(U'q'));
  EXPECT_NE(screen().find("(y/n)"), std::string::npos) << canvas_.text();
  expect_emergency_stop_works();
  key(Key::character(U'n'));
  EXPECT_FALSE(app_->done());
  // the verdict form
  start_trial();
  key(Key::of(Key::Kind::kEnter));
  ASSERT_TRUE(eventually([&] { return app_->runner().guide().stage() == GuideStage::kJudge; }));
  ASSERT_NE(screen().find("Judge the trial"), std::string::npos) << canvas_.text();
  key(Key::character(U'f'));
  expect_emergency_stop_works();
  // the trial no longer waits for a verdict: the form is gone
  EXPECT_EQ(screen().find("Judge the trial"), std::string::npos) << canvas_.text();
}

}  // namespace
}  // namespace graspctl::tui
