// A real-hand trial's control cycle allocates nothing: every allocation of the process is counted
// through a replaced global operator new, and between two cycles of run_hand_trial (the polls of
// the guide, the controller, the metrics) none may happen, except in the cycles where the guide is
// told something (place, judge) or hands over its verdict. The backend here is the simulated hand
// in process, whose physics (ODE's collision detection) is not real-time code and does allocate:
// what happens inside its calls is counted apart (on a real hand those calls are the CAN driver's,
// whose cycle has its own allocation-free design).
#include <gtest/gtest.h>

#include "sim/held_hand.hpp"
#include "tests/support/allocation_counter.hpp"
#include "trials/hand_trial.hpp"

namespace graspctl {
namespace {

// the simulated hand, with the allocations inside its calls counted apart
class CountingBackend final : public HandBackend {
 public:
  explicit CountingBackend(HandBackend& hand) : hand_(hand) {}
  long inside = 0;
  const HandModel& model() const noexcept override { return hand_.model(); }
  double cycle_period() const noexcept override { return hand_.cycle_period(); }
  BackendStatus read(HandState& out) noexcept override {
    return counted([&] { return hand_.read(out); });
  }
  BackendStatus write(const TorqueCommand& command) noexcept override {
    return counted([&] { return hand_.write(command); });
  }
  BackendStatus wait_next_cycle() noexcept override {
    return counted([&] { return hand_.wait_next_cycle(); });
  }
  FaultReport fault() const noexcept override { return hand_.fault(); }

 private:
  template <class Call>
  BackendStatus counted(Call call) noexcept {
    const long before = test::allocations();
    const BackendStatus st = call();
    inside += test::allocations() - before;
    return st;
  }
  HandBackend& hand_;
};

// counts the allocations between two cycles, leaving out the cycles in which it was told
// something or answered with a verdict
class CountingGuide final : public TrialGuide {
 public:
  long quiet_cycles = 0;
  long allocations = 0;
  long backend_allocations = 0;  // of which inside the backend's calls
  const CountingBackend* backend = nullptr;
  void place(const TrialSpec&) override { excused_ = true; }
  GuideAnswer placed() noexcept override {
    return ++polls_ < 50 ? GuideAnswer::kWait : GuideAnswer::kGo;
  }
  void on_cycle(const TrialCycle&) noexcept override {
    const long now = test::allocations();
    const long inside = backend->inside;
    if (have_last_ && !excused_) {
      allocations += now - last_;
      backend_allocations += inside - last_inside_;
      ++quiet_cycles;
    }
    excused_ = false;
    last_ = now;
    last_inside_ = inside;
    have_last_ = true;
  }
  void judge(const TrialResult&) override { excused_ = true; }
  GuideAnswer verdict(Verdict& out) noexcept override {
    if (++verdicts_ < 50) return GuideAnswer::kWait;
    out = given_;  // the verdict's strings are short: no allocation either way
    excused_ = true;
    return GuideAnswer::kGo;
  }

 private:
  Verdict given_{Outcome::kSuccess, "", "ok", "ana"};
  int polls_ = 0;
  int verdicts_ = 0;
  long last_ = 0;
  long last_inside_ = 0;
  bool have_last_ = false;
  bool excused_ = false;
};

TEST(HandTrialCycle, NeverAllocates) {
  // the counter itself works
  const long before_probe = test::allocations();
  void* volatile probe = ::operator new(16);
  ::operator delete(probe);
  ASSERT_EQ(test::allocations(), before_probe + 1);

  for (int form : {2, 3}) {
    sim::HeldHandSetup setup;
    setup.object = &ObjectCatalogue::default_catalogue().get("glue_stick");
    setup.form = form;
    setup.offset_x = 0.005;
    sim::HeldHand held(setup);
    CountingGuide guide;
    TrialSpec spec;
    spec.form = form;
    spec.offset_x = 0.005;
    CountingBackend backend(held.backend());
    guide.backend = &backend;
    const long inside_before = backend.inside;
    const TrialResult r = run_hand_trial(spec, backend, guide);
    EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.failure_reason;
    EXPECT_GT(guide.quiet_cycles, 1000) << "form " << form;
    // what the trial allocated between two cycles, without the simulated hand's own
    EXPECT_EQ(guide.allocations - guide.backend_allocations, 0) << "form " << form;
    EXPECT_GE(backend.inside, inside_before);
  }
}

}  // namespace
}  // namespace graspctl
