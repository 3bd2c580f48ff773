// The hand falling silent in real time: the emulator in its own thread, free-running at 1 kHz, a
// thread that keeps the virtual bus at full load with garbage, the host's loop in the test's
// thread, all on the steady clock. Many runs; the time from the hand's last state to the host's
// first zero-torque command goes to the test report (worst and median; run the program with
// --gtest_output=xml:FILE to keep it). It is a measurement, not a pass/fail bound: a loaded
// machine may hold any thread for longer than the deadline, which the simulated-time tests
// (can_fault_test.cpp) take out of the picture. What is asserted holds on any machine:
// the host notices, says why, and commands zero torque with the motors off.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <thread>
#include <vector>

#include "drivers/socketcan.hpp"
#include "protocol/data_files.hpp"
#include "tests/drivers/fault_bench.hpp"

namespace graspctl::can::test {
namespace {

// a transport that notes when the last state frame went out and when zero commands did
class TimedEnd final : public Transport {
 public:
  TimedEnd(Transport& inner, Clock& clock) : inner_(inner), clock_(clock) {}
  IoStatus send(const Frame& frame, double timeout) noexcept override {
    const MessageType type = classify(frame);
    if (type == MessageType::kStateFd) last_state_ = clock_.now();
    CommandMsg m;
    if (decode_command(frame, m) == DecodeStatus::kOk && !m.enable && first_zero_ < 0) {
      first_zero_ = clock_.now();
    }
    return inner_.send(frame, timeout);
  }
  IoStatus receive(Frame& out, double timeout) noexcept override {
    return inner_.receive(out, timeout);
  }
  std::uint64_t dropped() const noexcept override { return inner_.dropped(); }
  //! Forgets the zero commands so far: the next one is the first after the fault.
  void arm() { first_zero_ = -1.0; }
  double last_state() const { return last_state_; }
  double first_zero() const { return first_zero_; }

 private:
  Transport& inner_;
  Clock& clock_;
  double last_state_ = -1.0;
  double first_zero_ = -1.0;
};

// every millisecond, garbage for the bus time the hand's and the host's frames leave free
void flood(VirtualEndpoint& end, const std::atomic<bool>& stop, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const BitTiming timing;
  Frame states[1];
  encode_state(BusMode::kFd, FingerStateMsg{}, states);
  Frame command;
  encode_command(BusMode::kFd, CommandMsg{}, command);
  const double free_time = 1e-3 - 5 * frame_time(states[0], timing) - frame_time(command, timing);
  auto next = std::chrono::steady_clock::now();
  while (!stop.load()) {
    for (double used = 0.0; used < free_time;) {
      const Frame f = garbage_frame(rng, BusMode::kFd);
      end.send(f);
      used += frame_time(f, timing);
    }
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
  }
}

struct RunResult {
  bool early = false;  // the host's watchdog fired before the hand was silenced (a held thread)
  double took = 0.0;   // last state to first zero command [s]
};

RunResult run_once(int run) {
  SteadyClock clock;
  VirtualBus bus(clock, 1 << 14);
  auto host_end = bus.connect(host_filters());
  auto hand_end = bus.connect({}, false);
  auto garbage_end = bus.connect({}, false);
  TimedEnd hand_side(*hand_end, clock);
  TimedEnd host_side(*host_end, clock);
  graspctl::test::TestHand hand(default_hand_model());
  EmulatorConfig ec;
  ec.command_timeout = 0.5;  // the hand's own watchdog is not what this measures
  HandEmulator emulator(hand, hand_side, clock, ec);
  std::atomic<bool> stop_hand{false};
  std::atomic<bool> stop_garbage{false};
  std::thread serve([&] { emulator.run(stop_hand); });
  std::thread garbage([&] { flood(*garbage_end, stop_garbage, static_cast<std::uint64_t>(run)); });

  CanHandBackend host(default_hand_model(), host_side, clock, default_config(BusMode::kFd));
  RunResult r;
  try {
    host.start();
    const int cycles = 30 + run % 40;
    HandState s;
    BackendStatus st = BackendStatus::kOk;
    for (int k = 0; k < cycles && st == BackendStatus::kOk; ++k) {
      host.read(s);
      TorqueCommand c;
      c.finger_count = s.finger_count;
      st = host.write(c);
      if (st == BackendStatus::kOk) st = host.wait_next_cycle();
    }
    r.early = st != BackendStatus::kOk;
    if (!r.early) {
      stop_hand = true;
      serve.join();
      host_side.arm();
      for (int k = 0; k < 100 && st == BackendStatus::kOk; ++k) {
        TorqueCommand c;
        c.finger_count = s.finger_count;
        host.read(s);
        st = host.write(c);
        if (st == BackendStatus::kOk) st = host.wait_next_cycle();
      }
    }
    EXPECT_NE(st, BackendStatus::kOk);
  } catch (const CanError& e) {
    ADD_FAILURE() << "run " << run << ": " << e.what();
  }
  stop_hand = true;
  if (serve.joinable()) serve.join();
  stop_garbage = true;
  garbage.join();
  EXPECT_EQ(host.fault().code, FaultCode::kStaleState) << host.fault().message.data();
  EXPECT_GE(host_side.first_zero(), 0.0) << "no zero-torque command";
  r.took = host_side.first_zero() - hand_side.last_state();
  return r;
}

TEST(CanFaultsRealTime, SilentHandUnderFullBusLoadIsStoppedAndTheTimeIsMeasured) {
  constexpr int kRuns = 30;
  std::vector<double> took;
  int early = 0;
  for (int run = 0; run < kRuns; ++run) {
    const RunResult r = run_once(run);
    if (r.early) {
      ++early;
    } else {
      took.push_back(r.took);
    }
  }
  ASSERT_FALSE(took.empty()) << "every run's watchdog fired before the hand fell silent";
  std::sort(took.begin(), took.end());
  // the figures go to the test report (--gtest_output=xml), not to the console
  RecordProperty("worst_ms", fmt::format("{:.2f}", took.back() * 1e3));
  RecordProperty("median_ms", fmt::format("{:.2f}", took[took.size() / 2] * 1e3));
  RecordProperty("runs_timed", static_cast<int>(took.size()));
  RecordProperty("runs_tripped_before_the_silence", early);
  // the watchdog never fires before its deadline
  EXPECT_GE(took.front(), default_config(BusMode::kFd).state_timeout - 1e-4);
}

}  // namespace
}  // namespace graspctl::can::test
