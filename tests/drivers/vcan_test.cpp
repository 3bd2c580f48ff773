// Tests on a real kernel CAN bus (vcan0), run inside qemu by tests/qemu/run-qemu-test.sh: the
// SocketCAN transport (CAN FD and classic frames, filters, timeouts), then the driver and the
// emulator on vcan0 through a closed-loop run that must replay the in-process run, ended by the
// emulator falling silent, which the driver's watchdog must notice within its deadline.
// Where vcan0 does not exist, every test skips and says why.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "drivers/can_hand_backend.hpp"
#include "drivers/hand_emulator.hpp"
#include "drivers/socketcan.hpp"
#include "protocol/data_files.hpp"
#include "tests/drivers/test_hand.hpp"
#include "tests/drivers/vcan.hpp"

namespace graspctl::can {
namespace {

constexpr const char* kIface = test::kVcanIface;

TEST(Vcan, FdAndClassicFramesCrossTheKernelBus) {
  REQUIRE_VCAN();
  SocketCanTransport a(kIface);
  SocketCanTransport b(kIface);
  ASSERT_TRUE(a.fd_capable());
  FingerStateMsg m;
  m.seq = 4242;
  m.finger = 3;
  m.q = {0.5, -0.25, 1.0};
  Frame frames[3];
  encode_state(BusMode::kFd, m, frames);
  ASSERT_EQ(a.send(frames[0]), IoStatus::kOk);
  Frame got;
  ASSERT_EQ(b.receive(got, 1.0), IoStatus::kOk);
  EXPECT_TRUE(got.fd);
  EXPECT_EQ(got.id, frames[0].id);
  EXPECT_EQ(got.len, frames[0].len);
  EXPECT_EQ(got.data, frames[0].data);
  FingerStateMsg back;
  ASSERT_EQ(decode_state(got, back), DecodeStatus::kOk);
  EXPECT_EQ(back.seq, 4242u);

  encode_state(BusMode::kClassic, m, frames);
  ASSERT_EQ(a.send(frames[1]), IoStatus::kOk);
  ASSERT_EQ(b.receive(got, 1.0), IoStatus::kOk);
  EXPECT_FALSE(got.fd);
  EXPECT_EQ(got.len, 8);
  EXPECT_EQ(got.id, frames[1].id);
  // a socket never receives its own frames
  EXPECT_EQ(a.receive(got, 0.0), IoStatus::kTimeout);
}

TEST(Vcan, FiltersAndTimeouts) {
  REQUIRE_VCAN();
  SocketCanOptions only_status;
  only_status.filters = {{id::kStatus, 0x7FF}};
  SocketCanTransport filtered(kIface, only_status);
  SocketCanTransport sender(kIface);
  Frame f;
  encode_control(ControlMsg{ControlOp::kEnable, 3}, f);
  ASSERT_EQ(sender.send(f), IoStatus::kOk);
  encode_status(StatusMsg{}, f);
  ASSERT_EQ(sender.send(f), IoStatus::kOk);
  Frame got;
  ASSERT_EQ(filtered.receive(got, 1.0), IoStatus::kOk);
  EXPECT_EQ(got.id, id::kStatus);  // the control frame did not pass
  SteadyClock clock;
  const double t0 = clock.now();
  EXPECT_EQ(filtered.receive(got, 0.05), IoStatus::kTimeout);
  EXPECT_GE(clock.now() - t0, 0.049);
  // a classic socket cannot send FD frames
  SocketCanOptions classic;
  classic.fd = false;
  SocketCanTransport c(kIface, classic);
  Frame fd;
  encode_command(BusMode::kFd, CommandMsg{}, fd);
  EXPECT_EQ(c.send(fd), IoStatus::kError);
}

// the same joint controller on both sides of the comparison
void pd(const HandState& s, TorqueCommand& cmd) {
  cmd = TorqueCommand{};
  cmd.finger_count = s.finger_count;
  const int n = s.finger_count;
  cmd.tau.leftCols(n) =
      (4.0 * (0.4 - s.q.leftCols(n).array()) - 1.0 * s.dq.leftCols(n).array()).matrix();
}

// The worst oversleep of 1 ms sleeps over about 0.2 s [s]: how late this machine wakes a thread
// now. No watchdog can fire sooner after its deadline than the scheduler lets it run; under a
// loaded host (qemu without KVM shares its cores) that is tens of ms.
double scheduling_lateness(const SteadyClock& clock) {
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double t0 = clock.now();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    worst = std::max(worst, clock.now() - t0 - 1e-3);
  }
  return worst;
}

TEST(Vcan, DriverAndEmulatorReplayTheInProcessRunThenTheWatchdogStopsIt) {
  REQUIRE_VCAN();
  for (const BusMode mode : {BusMode::kFd, BusMode::kClassic}) {
    SteadyClock clock;
    SocketCanOptions hand_side;
    hand_side.fd = mode == BusMode::kFd;
    SocketCanTransport hand_bus(kIface, hand_side);
    test::TestHand hand(default_hand_model());
    EmulatorConfig ec;
    ec.bus = mode;
    ec.lockstep = true;  // a machine without KVM is slow: the replay must not depend on speed
    ec.rate_hz = mode == BusMode::kFd ? 1000.0 : 200.0;
    ec.command_timeout = 2.0;
    HandEmulator emulator(hand, hand_bus, clock, ec,
                          [](const char* line) { std::fprintf(stderr, "%s\n", line); });
    std::atomic<bool> stop{false};
    std::thread serve([&] { emulator.run(stop); });

    CanBackendConfig bc = default_config(mode);
    bc.rate_hz = ec.rate_hz;
    bc.state_timeout = 0.25;
    const double lateness = scheduling_lateness(clock);
    auto backend = open_can_backend(std::string("can:") + kIface, default_hand_model(), bc);
    backend->start();
    constexpr int kCycles = 400;
    HandState s;
    TorqueCommand cmd;
    int done = 0;
    for (; done < kCycles; ++done) {
      if (backend->read(s) != BackendStatus::kOk) break;
      pd(s, cmd);
      if (backend->write(cmd) != BackendStatus::kOk) break;
      if (backend->wait_next_cycle() != BackendStatus::kOk) break;
    }
    EXPECT_EQ(done, kCycles) << backend->fault().message.data();
    EXPECT_EQ(backend->counters().states_lost, 0u);
    EXPECT_EQ(backend->counters().malformed, 0u);
    EXPECT_EQ(emulator.counters().commands_lost, 0u);

    // the emulator falls silent: the driver's watchdog must stop the run within its deadline,
    // give or take 20 ms and how late the machine woke threads before the run
    stop = true;
    serve.join();
    backend->read(s);
    pd(s, cmd);
    backend->write(cmd);
    const BackendStatus ended = backend->wait_next_cycle();
    EXPECT_EQ(ended, BackendStatus::kTimeout);
    EXPECT_EQ(backend->fault().code, FaultCode::kStaleState);
    const double detected = backend->fault().time - backend->last_state_time();
    EXPECT_GE(detected, bc.state_timeout - 1e-3);
    EXPECT_LE(detected, bc.state_timeout + 0.02 + lateness)
        << "watchdog late by " << detected - bc.state_timeout << " s, threads woke up to "
        << lateness << " s late";
    std::printf(
        "vcan0 %s: %d cycles, watchdog fired %.1f ms after the last state (deadline %.1f ms"
        ", threads woke up to %.1f ms late), bus load %.1f %%\n",
        mode == BusMode::kFd ? "FD" : "classic", done, detected * 1e3, bc.state_timeout * 1e3,
        lateness * 1e3, backend->bus_load() * 100.0);

    // the same run in process: the hand went through the same motion, up to the quantisation
    test::TestHand reference(default_hand_model());
    for (std::uint64_t k = 0; k < emulator.counters().cycles; ++k) {
      reference.read(s);
      pd(s, cmd);
      clamp_to_limits(reference.model(), cmd);
      reference.write(cmd);
      reference.wait_next_cycle();
    }
    EXPECT_EQ(emulator.counters().cycles, static_cast<std::uint64_t>(kCycles));
    EXPECT_LT((reference.state().q - hand.state().q).cwiseAbs().maxCoeff(), 2e-4);
  }
}

}  // namespace
}  // namespace graspctl::can
