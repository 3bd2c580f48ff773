// On a real kernel CAN bus (vcan0, inside qemu): a whole grasp trial of the two-finger glue stick
// through the CAN link (the lockstep emulator serving the simulated hand on one socket, the
// driver on another) ends as the same trial in process ends: the same outcome and reason, the
// metrics within the tolerances of the protocol's fixed-point fields. Then the hand commands'
// exchange (status, enable, disable, emergency stop, enable again) against a free-running emulator
// of the held hand, as `graspctl hand ... --iface vcan0` does it against `graspctl hand-emulator`.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "drivers/hand_emulator.hpp"
#include "drivers/socketcan.hpp"
#include "protocol/object_catalogue.hpp"
#include "sim/held_hand.hpp"
#include "sim/ode_support.hpp"
#include "tests/drivers/vcan.hpp"
#include "tests/support/trial_compare.hpp"
#include "trials/can_link.hpp"

namespace graspctl {
namespace {

constexpr const char* kIface = test::kVcanIface;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The whole script, every stage, in under a third of the simulated time: without KVM the emulated
// CPU is some fifty times slower than the host, and a trial of the default script (4.3 s
// simulated) takes over a minute in process alone.
TrialOptions short_script() {
  TrialOptions o;
  o.settle_time = 0.02;
  o.approach_distance = 0.02;
  o.approach_time = 0.1;
  o.squeeze_wait = 0.05;
  o.lift_height = 0.03;
  o.lift_time = 0.2;
  o.hold_time = 0.15;
  return o;
}

TEST(VcanSim, WholeGraspTrialThroughVcanIsTheInProcessTrial) {
  REQUIRE_VCAN();
  TrialSpec spec;
  spec.object = "glue_stick";
  spec.form = 2;
  spec.strategy = Strategy::kAdaptive;
  spec.seed = 3;

  // the trial in process on one core while the trial through vcan0 runs on the other (the
  // trial through wire_link, which it equals to the last digit, is left to the virtual bus's
  // tests: a third trial would double this test's time)
  TrialResult local;
  double local_s = 0.0;
  std::thread reference([&] {
    const auto t0 = std::chrono::steady_clock::now();
    local = run_trial(spec, short_script());
    local_s = seconds_since(t0);
  });
  CanLinkConfig config;
  config.iface = kIface;
  config.log = [](const char* line) { std::fprintf(stderr, "%s\n", line); };
  TrialOptions can = short_script();
  can.hand_link = can_link(config);
  const auto t0 = std::chrono::steady_clock::now();
  const TrialResult through = run_trial(spec, can);
  const double can_s = seconds_since(t0);
  reference.join();

  test::expect_close_result(through, local, test::Tolerance{}, "vcan0 vs in process");
  EXPECT_EQ(through.outcome, Outcome::kSuccess) << through.failure_reason;
  EXPECT_GT(through.metrics.simulated_time, 1.0);
  std::printf(
      "vcan0 trial, seed %llu: %s%s%s through CAN and in process, %.2f s simulated; wall time "
      "%.1f s through vcan0, %.1f s in process\n",
      static_cast<unsigned long long>(spec.seed), to_string(through.outcome),
      through.failure_reason.empty() ? "" : " ", through.failure_reason.c_str(),
      through.metrics.simulated_time, can_s, local_s);
}

// what the hand commands listen for: the latest status frame, and whether a state came
struct Heard {
  std::optional<can::StatusMsg> status;
  int states = 0;
};

// listens until done() or the timeout [s]; true when done
template <class Done>
bool listen(can::SocketCanTransport& bus, Heard& heard, double timeout, Done done) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const double left = timeout - seconds_since(t0);
    if (left <= 0) return false;
    can::Frame f;
    const can::IoStatus s = bus.receive(f, left);
    if (s == can::IoStatus::kError) return false;
    if (s != can::IoStatus::kOk) continue;
    const can::MessageType t = can::classify(f);
    can::StatusMsg st;
    if (t == can::MessageType::kStatus && can::decode_status(f, st) == can::DecodeStatus::kOk) {
      heard.status = st;
    }
    if (t == can::MessageType::kStateFd) ++heard.states;
    if (done()) return true;
  }
}

// the frames of `graspctl hand enable|disable|estop`, then the status it waits for
bool change(can::SocketCanTransport& bus, can::HandMode wanted, double timeout) {
  can::Frame f;
  if (wanted == can::HandMode::kEstop) {
    can::encode_stop(can::StopMsg{can::StopSource::kHost, can::StopReason::kOperator, 1}, f);
    EXPECT_EQ(bus.send(f, 0.1), can::IoStatus::kOk);
  } else if (wanted == can::HandMode::kEnabled) {
    can::encode_control(can::ControlMsg{can::ControlOp::kClear, 1}, f);
    EXPECT_EQ(bus.send(f, 0.1), can::IoStatus::kOk);
    can::encode_control(can::ControlMsg{can::ControlOp::kEnable, 2}, f);
    EXPECT_EQ(bus.send(f, 0.1), can::IoStatus::kOk);
  } else {
    can::encode_control(can::ControlMsg{can::ControlOp::kDisable, 1}, f);
    EXPECT_EQ(bus.send(f, 0.1), can::IoStatus::kOk);
  }
  Heard heard;
  return listen(bus, heard, timeout, [&] { return heard.status && heard.status->mode == wanted; });
}

// The graspctl binary needs OSMesa, whose LLVM alone is over 100 MB: too much to carry into the
// initramfs. The commands are thin over the transport and the codec, so the test makes the same
// calls: the emulator as `graspctl hand-emulator --iface vcan0` runs it (the held hand, free
// running at 1 kHz, 20 ms command watchdog), and the frames each hand command sends and waits for.
TEST(VcanSim, HandCommandsAgainstARunningEmulator) {
  REQUIRE_VCAN();
  sim::HeldHandSetup setup;
  setup.object = &ObjectCatalogue::default_catalogue().get("glue_stick");
  sim::HeldHand held(setup);
  can::SocketCanTransport hand_bus(kIface);
  can::SteadyClock clock;
  can::EmulatorConfig ec;
  ec.command_timeout = 0.020;
  can::HandEmulator emulator(held.backend(), hand_bus, clock, ec,
                             [](const char* line) { std::fprintf(stderr, "%s\n", line); });
  std::atomic<bool> stop{false};
  std::thread serve([&] {
    sim::ensure_ode_thread();
    emulator.run(stop);
  });

  constexpr double kTimeout = 5.0;  // the commands' --timeout-ms, generous for an emulated CPU
  can::SocketCanTransport host(kIface);
  // hand status: a status frame and the states after it
  Heard heard;
  EXPECT_TRUE(listen(host, heard, kTimeout, [&] { return heard.status && heard.states > 12; }));
  ASSERT_TRUE(heard.status.has_value());
  EXPECT_EQ(heard.status->mode, can::HandMode::kDisabled);
  EXPECT_EQ(heard.status->rate_hz, 1000);
  EXPECT_EQ(heard.status->command_timeout_ms, 20);
  EXPECT_EQ(heard.status->bus, can::BusMode::kFd);
  // hand enable: enabled, then limp by the emulator's own watchdog, since no torque commands come
  EXPECT_TRUE(change(host, can::HandMode::kEnabled, kTimeout));
  Heard later;
  EXPECT_TRUE(listen(host, later, kTimeout,
                     [&] { return later.status && later.status->mode == can::HandMode::kLimp; }));
  EXPECT_TRUE(change(host, can::HandMode::kDisabled, kTimeout));
  EXPECT_TRUE(change(host, can::HandMode::kEstop, kTimeout));
  // an enable clears the emergency stop first
  EXPECT_TRUE(change(host, can::HandMode::kEnabled, kTimeout));
  EXPECT_TRUE(change(host, can::HandMode::kDisabled, kTimeout));

  stop = true;
  serve.join();
  const can::EmulatorCounters& c = emulator.counters();
  EXPECT_EQ(c.stops, 1u);
  EXPECT_GE(c.watchdog_trips, 1u);
  EXPECT_EQ(c.malformed, 0u);
  EXPECT_TRUE(held.backend().applied_torque().isZero());
  std::printf(
      "vcan0 hand commands: status, enable, disable, estop, enable, disable answered; "
      "%llu emulator cycles\n",
      static_cast<unsigned long long>(c.cycles));
}

}  // namespace
}  // namespace graspctl
