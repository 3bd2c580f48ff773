// The hand's safety under CAN faults, on the virtual bus in simulated time (tests/drivers/
// fault_bench.hpp), with the bus kept at full load by garbage frames: the hand falls silent, its
// loop freezes, the host's controller goes bus-off, the host dies. For many seeded runs of each:
// the torque command goes to zero within the documented deadline (docs/can-protocol.md,
// "Watchdogs"; the worst of the runs is printed), the driver reports the fault, and recovery
// re-syncs the command to the measured state before the hand moves again.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "protocol/data_files.hpp"
#include "tests/drivers/fault_bench.hpp"

namespace graspctl::can::test {
namespace {

constexpr int kRunsPerCase = 40;

const char* bus_name(BusMode bus) {
  return bus == BusMode::kFd ? "fd_1khz" : "classic_200hz";
}

// the host's control law: joints drawn to 0.3 rad
TorqueCommand pd(const HandState& s, double target = 0.3) {
  TorqueCommand c;
  c.finger_count = s.finger_count;
  const int n = s.finger_count;
  c.tau.leftCols(n) = 5.0 * (target - s.q.leftCols(n).array()).matrix() - 1.0 * s.dq.leftCols(n);
  return c;
}

BackendStatus host_cycle(CanHandBackend& host) {
  HandState s;
  BackendStatus st = host.read(s);
  if (st != BackendStatus::kOk) return st;
  st = host.write(pd(s));
  if (st != BackendStatus::kOk) return st;
  return host.wait_next_cycle();
}

// the first command at or after t_ns, and whether every one after it is zero (up to the end)
const SentCommand* first_after(const std::vector<SentCommand>& sent, std::int64_t t_ns) {
  for (const SentCommand& c : sent) {
    if (c.t_ns >= t_ns) return &c;
  }
  return nullptr;
}

std::int64_t deadline_ns(const FaultBench& b, Fault fault) {
  // bus-off: at once (the error frame is handled as it arrives); else the host's watchdog
  return fault == Fault::kBusOff ? 0 : std::llround(b.config().state_timeout * 1e9);
}

FaultCode expected_code(Fault fault) {
  return fault == Fault::kBusOff ? FaultCode::kBusError : FaultCode::kStaleState;
}

struct Worst {
  double ms = 0.0;
  double load = 1.0;
};

// one run: a link under garbage, the fault at a random moment, the check, then recovery
void run_case(std::uint64_t seed, BusMode bus, Fault fault, Worst& worst) {
  SCOPED_TRACE(testing::Message() << to_string(fault) << ", "
                                  << (bus == BusMode::kFd ? "FD" : "classic") << ", seed " << seed);
  std::mt19937_64 rng(seed);
  FaultBench b(seed, bus, true);
  b.host().start();
  const std::int64_t p = b.period_ns();
  const std::int64_t t_fault = b.now_ns() + static_cast<std::int64_t>(20 + rng() % 60) * p +
                               static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(p));
  b.fault_at(fault, t_fault);

  // the link runs under full load until the fault
  BackendStatus st = BackendStatus::kOk;
  int cycles = 0;
  while (st == BackendStatus::kOk && cycles < 1000) {
    st = host_cycle(b.host());
    ++cycles;
  }
  ASSERT_LT(cycles, 1000) << "the fault never ended the run";
  b.host().drain();
  EXPECT_EQ(b.host().counters().states_lost, 0u);
  EXPECT_EQ(b.emulator().counters().watchdog_trips, 0u);
  EXPECT_EQ(b.host().counters().malformed + b.host().counters().unexpected, b.garbage_to_host());

  // the fault is reported as what it is
  const FaultReport report = b.host().fault();
  EXPECT_EQ(report.code, expected_code(fault)) << report.message.data();
  EXPECT_EQ(st, fault == Fault::kBusOff ? BackendStatus::kFault : BackendStatus::kTimeout);
  EXPECT_NE(report.message[0], '\0');

  // zero torque within the deadline, and never a torque again until recovery
  const std::int64_t t_ref =
      fault == Fault::kBusOff ? b.fault_began() : b.last_state_before_fault();
  const SentCommand* zero = first_after(b.sent(), t_ref);
  // the answer to the last fresh state may come first (sent at the state's own time)
  if (zero != nullptr && !zero->zero && zero->t_ns == t_ref)
    zero = first_after(b.sent(), t_ref + 1);
  ASSERT_NE(zero, nullptr) << "no command after the fault";
  EXPECT_TRUE(zero->zero);
  const std::int64_t zero_at = zero->t_ns;  // (sent() grows: no pointer into it from here on)
  const std::int64_t took = zero_at - t_ref;
  // (+1 ns: a deadline in seconds lands on the clock's nanosecond grid rounded up)
  EXPECT_LE(took, deadline_ns(b, fault) + 1);
  worst.ms = std::max(worst.ms, static_cast<double>(took) * 1e-6);
  worst.load = std::min(worst.load, b.load_at_fault());

  // the outage goes on for a while; the host keeps the pace, commanding zero
  const std::int64_t outage_end = b.now_ns() + static_cast<std::int64_t>(10 + rng() % 40) * p;
  while (b.now_ns() < outage_end)
    EXPECT_NE(b.host().wait_next_cycle(), BackendStatus::kOk);
  for (const SentCommand& c : b.sent()) {
    if (c.t_ns >= zero_at) {
      EXPECT_TRUE(c.zero) << "a torque at " << c.t_ns * 1e-6 << " ms";
    }
  }
  // someone moved the limp fingers meanwhile
  HandState before;
  b.host().read(before);
  b.hand().state().q.array() += 0.05;
  b.hand().state().dq.setZero();
  b.end_fault();

  // recovery: a command computed before reading the fresh state is refused
  ASSERT_EQ(b.host().recover(), BackendStatus::kOk) << b.host().fault().message.data();
  const std::size_t refused_at = b.sent().size();
  EXPECT_NE(b.host().write(pd(before)), BackendStatus::kOk);
  ASSERT_GT(b.sent().size(), refused_at);
  EXPECT_TRUE(b.sent().back().zero);
  // the command resumes from the measured state, not from the one before the fault
  HandState s;
  ASSERT_EQ(b.host().read(s), BackendStatus::kOk);
  EXPECT_NEAR(s.q(1, 1), b.hand().state().q(1, 1), 2e-3);
  EXPECT_GT(std::abs(s.q(1, 1) - before.q(1, 1)), 0.04);
  ASSERT_EQ(b.host().write(pd(s)), BackendStatus::kOk);
  // (classic CAN: one frame per finger, its torques first)
  const CommandMsg& resumed =
      bus == BusMode::kFd ? b.sent().back().msg : b.sent()[b.sent().size() - 4].msg;
  const double sent_tau = bus == BusMode::kFd ? resumed.tau[1][1] : resumed.tau[0][1];
  EXPECT_TRUE(resumed.enable);
  TorqueCommand expected = pd(s);
  clamp_to_limits(default_hand_model(), expected);
  EXPECT_NEAR(sent_tau, expected.tau(1, 1), 2 * kTorqueScale);
  // and the link runs on under the same load
  st = b.host().wait_next_cycle();
  for (int k = 0; k < 20 && st == BackendStatus::kOk; ++k)
    st = host_cycle(b.host());
  EXPECT_EQ(st, BackendStatus::kOk) << b.host().fault().message.data();
}

void run_cases(Fault fault) {
  for (const BusMode bus : {BusMode::kFd, BusMode::kClassic}) {
    Worst worst;
    for (int k = 0; k < kRunsPerCase; ++k) {
      run_case(1000 * static_cast<std::uint64_t>(fault) + static_cast<std::uint64_t>(k), bus, fault,
               worst);
    }
    // the figures go to the test report (--gtest_output=xml), not to the console
    const std::string key = fmt::format("{}_{}", to_string(fault), bus_name(bus));
    testing::Test::RecordProperty(key + "_worst_ms", fmt::format("{:.3f}", worst.ms));
    testing::Test::RecordProperty(key + "_lowest_load", fmt::format("{:.2f}", worst.load));
    EXPECT_GE(worst.load, 0.95);
  }
}

TEST(CanFaults, SilentHandUnderFullBusLoadZeroesTorqueWithinTheWatchdogDeadline) {
  run_cases(Fault::kSilence);
}

TEST(CanFaults, FrozenHandRepeatingItsLastStateZeroesTorqueWithinTheWatchdogDeadline) {
  run_cases(Fault::kFrozen);
}

TEST(CanFaults, BusOffUnderFullBusLoadZeroesTorqueAtOnce) {
  run_cases(Fault::kBusOff);
}

// the other side: the host dies mid-run, garbage goes on; the hand's own watchdog goes limp
TEST(CanFaults, HandGoesLimpWithinItsDeadlineWhenTheHostDiesUnderFullBusLoad) {
  for (const BusMode bus : {BusMode::kFd, BusMode::kClassic}) {
    double worst_ms = 0.0;
    for (int k = 0; k < kRunsPerCase; ++k) {
      SCOPED_TRACE(testing::Message() << "seed " << k);
      FaultBench b(static_cast<std::uint64_t>(k), bus, true);
      b.host().start();
      const int cycles = 10 + k % 50;
      for (int c = 0; c < cycles; ++c)
        ASSERT_EQ(host_cycle(b.host()), BackendStatus::kOk);
      const std::int64_t last_command = b.sent().back().t_ns;
      b.silence_host();
      const double timeout = bus == BusMode::kFd ? 0.020 : 0.050;
      b.run_until(b.now_ns() + std::llround(3 * timeout * 1e9));
      ASSERT_EQ(b.emulator().mode(), HandMode::kLimp);
      EXPECT_EQ(b.emulator().last_fault(), HandFault::kCommandWatchdog);
      EXPECT_FALSE(b.hand().last_command().enabled);
      // the hand checks once per cycle and takes a command at its next cycle
      const double took_ms = static_cast<double>(b.went_limp() - last_command) * 1e-6;
      EXPECT_LE(took_ms, (timeout + 2.0 * b.period_ns() * 1e-9) * 1e3);
      worst_ms = std::max(worst_ms, took_ms);
    }
    testing::Test::RecordProperty(fmt::format("host_dies_{}_worst_ms", bus_name(bus)),
                                  fmt::format("{:.3f}", worst_ms));
  }
}

}  // namespace
}  // namespace graspctl::can::test
