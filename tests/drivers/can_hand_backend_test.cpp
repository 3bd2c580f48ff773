// CanHandBackend on the virtual bus with a test clock: the cyclic exchange, clamping, the host
// watchdog, bus errors, emergency stops, malformed frames, recovery from the measured state.
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <cmath>
#include <random>

#include "drivers/can_hand_backend.hpp"
#include "drivers/socketcan.hpp"
#include "drivers/virtual_bus.hpp"
#include "protocol/data_files.hpp"

namespace graspctl::can {
namespace {

// the hand's end of the bus, scripted by the test
struct Rig {
  explicit Rig(BusMode bus = BusMode::kFd)
      : config(default_config(bus)),
        bus_(clock),
        host_end(bus_.connect()),
        hand_end(bus_.connect()),
        backend(default_hand_model(), *host_end, clock, config) {}

  void status(HandMode mode) {
    StatusMsg s;
    s.mode = mode;
    s.bus = config.bus;
    s.rate_hz = static_cast<std::uint16_t>(config.rate_hz);
    Frame f;
    encode_status(s, f);
    hand_end->send(f);
  }
  // one complete state: finger f, joint j at value base + f + j/10
  void state(std::uint32_t seq, double base = 0.1, HandMode mode = HandMode::kEnabled) {
    for (int f = 0; f < 5; ++f) {
      FingerStateMsg m;
      m.seq = seq;
      m.mode = mode;
      m.finger = f;
      for (int j = 0; j < 3; ++j) {
        m.q[static_cast<std::size_t>(j)] = base + 0.1 * f + 0.01 * j;
        m.dq[static_cast<std::size_t>(j)] = -base;
        m.tau[static_cast<std::size_t>(j)] = 0.001 * j;
      }
      Frame frames[3];
      const int n = encode_state(config.bus, m, frames);
      for (int k = 0; k < n; ++k)
        hand_end->send(frames[k]);
    }
  }
  void start() {
    status(HandMode::kEnabled);
    state(0);
    backend.start();
    drain_hand();
  }
  // the commands the host sent since the last call (FD: one frame each)
  std::vector<CommandMsg> commands() {
    std::vector<CommandMsg> out;
    Frame f;
    while (hand_end->receive(f, 0.0) == IoStatus::kOk) {
      CommandMsg m;
      if (decode_command(f, m) == DecodeStatus::kOk) out.push_back(m);
    }
    return out;
  }
  void drain_hand() { commands(); }

  ManualClock clock;
  CanBackendConfig config;
  VirtualBus bus_;
  std::unique_ptr<VirtualEndpoint> host_end;
  std::unique_ptr<VirtualEndpoint> hand_end;
  CanHandBackend backend;
};

TEST(CanHandBackend, StartWithoutAHandThrowsAfterTheConnectTimeout) {
  Rig rig;
  const double t0 = rig.clock.now();
  EXPECT_THROW(rig.backend.start(), CanError);
  EXPECT_GE(rig.clock.now() - t0, rig.config.connect_timeout);
  // it asked the hand to enable
  Frame f;
  ASSERT_EQ(rig.hand_end->receive(f, 0.0), IoStatus::kOk);
  EXPECT_EQ(classify(f), MessageType::kControl);
}

TEST(CanHandBackend, StartRefusesAHandInEmergencyStop) {
  Rig rig;
  rig.status(HandMode::kEstop);
  try {
    rig.backend.start();
    FAIL() << "start() accepted a stopped hand";
  } catch (const CanError& e) {
    EXPECT_NE(std::string(e.what()).find("emergency_stop"), std::string::npos) << e.what();
  }
}

TEST(CanHandBackend, ExchangesStateAndCommandsEveryCycle) {
  Rig rig;
  rig.start();
  HandState s;
  ASSERT_EQ(rig.backend.read(s), BackendStatus::kOk);
  EXPECT_EQ(s.finger_count, 5);
  EXPECT_NEAR(s.q(2, 3), 0.1 + 0.3 + 0.02, 1e-4);
  EXPECT_NEAR(s.dq(0, 0), -0.1, 1e-3);
  for (std::uint32_t k = 1; k <= 50; ++k) {
    TorqueCommand cmd;
    cmd.finger_count = 5;
    cmd.tau(1, 2) = 0.001 * k;
    ASSERT_EQ(rig.backend.write(cmd), BackendStatus::kOk);
    const auto sent = rig.commands();
    ASSERT_EQ(sent.size(), 1u);
    EXPECT_EQ(sent[0].seq, k);  // +1 per command
    EXPECT_TRUE(sent[0].enable);
    EXPECT_NEAR(sent[0].tau[2][1], 0.001 * k, kTorqueScale);
    rig.clock.advance(0.001);
    rig.state(k, 0.1 + 0.001 * k);
    ASSERT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kOk);
    ASSERT_EQ(rig.backend.read(s), BackendStatus::kOk);
    EXPECT_EQ(s.sequence, k);
    EXPECT_NEAR(s.time, 0.001 * k, 1e-12);
    EXPECT_NEAR(s.q(0, 0), 0.1 + 0.001 * k, 1e-4);
  }
  EXPECT_EQ(rig.backend.counters().states, 51u);
  EXPECT_EQ(rig.backend.counters().states_lost, 0u);
  EXPECT_EQ(rig.backend.counters().commands, 50u);
  EXPECT_EQ(rig.backend.counters().late_cycles, 0u);
  EXPECT_GT(rig.backend.bus_load(), 0.3);  // 50 cycles of FD traffic in 50 ms
  EXPECT_LT(rig.backend.bus_load(), 0.8);
}

TEST(CanHandBackend, CommandsAreClampedToTheJointTorqueLimits) {
  Rig rig;
  rig.start();
  const HandModel& model = default_hand_model();
  std::mt19937_64 rng(811);
  std::uniform_real_distribution<double> torque(-3.0, 3.0);
  std::uint64_t expected_clamps = 0;
  for (int c = 0; c < 500; ++c) {
    TorqueCommand cmd;
    cmd.finger_count = 5;
    for (int f = 0; f < 5; ++f) {
      for (int j = 0; j < 3; ++j)
        cmd.tau(j, f) = torque(rng);
    }
    if (c % 7 == 0) cmd.tau(0, 1) = std::nan("");
    for (int f = 0; f < 5; ++f) {
      for (int j = 0; j < 3; ++j) {
        const double limit = model.finger(f).joints[static_cast<std::size_t>(j)].max_torque;
        if (!std::isfinite(cmd.tau(j, f)) || std::abs(cmd.tau(j, f)) > limit) ++expected_clamps;
      }
    }
    ASSERT_EQ(rig.backend.write(cmd), BackendStatus::kOk);
    const auto sent = rig.commands();
    ASSERT_EQ(sent.size(), 1u);
    for (int f = 0; f < 5; ++f) {
      for (int j = 0; j < 3; ++j) {
        const double limit = model.finger(f).joints[static_cast<std::size_t>(j)].max_torque;
        const double want =
            std::isfinite(cmd.tau(j, f)) ? std::clamp(cmd.tau(j, f), -limit, limit) : 0.0;
        const double got = sent[0].tau[static_cast<std::size_t>(f)][static_cast<std::size_t>(j)];
        EXPECT_LE(std::abs(got), limit + kTorqueScale / 2);
        EXPECT_NEAR(got, want, kTorqueScale / 2 + 1e-12);
      }
    }
  }
  EXPECT_EQ(rig.backend.counters().clamped, expected_clamps);
  EXPECT_GT(expected_clamps, 0u);
}

TEST(CanHandBackend, WatchdogStopsTheHandWithinItsDeadline) {
  for (const BusMode mode : {BusMode::kFd, BusMode::kClassic}) {
    Rig rig(mode);
    rig.start();
    HandState s;
    rig.backend.read(s);
    const double last_state = rig.clock.now();
    TorqueCommand cmd;
    cmd.finger_count = 5;
    cmd.tau.setConstant(0.2);
    ASSERT_EQ(rig.backend.write(cmd), BackendStatus::kOk);
    rig.drain_hand();
    // the hand falls silent
    EXPECT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kTimeout);
    const FaultReport fault = rig.backend.fault();
    EXPECT_EQ(fault.code, FaultCode::kStaleState);
    EXPECT_GE(fault.time - last_state, rig.config.state_timeout - 1e-9);
    EXPECT_LE(fault.time - last_state, rig.config.state_timeout + 1e-6);
    EXPECT_NE(std::string(fault.message.data()).find("no fresh hand state"), std::string::npos);
    EXPECT_EQ(rig.backend.counters().watchdog_trips, 1u);
    // zero torque, motors off, at once
    const auto sent = rig.commands();
    ASSERT_FALSE(sent.empty());
    for (const CommandMsg& m : sent) {
      EXPECT_FALSE(m.enable);
      for (const auto& finger : m.tau) {
        for (double t : finger)
          EXPECT_EQ(t, 0.0);
      }
    }
    // and every write after it sends zero torque too
    EXPECT_EQ(rig.backend.write(cmd), BackendStatus::kFault);
    for (const CommandMsg& m : rig.commands())
      EXPECT_FALSE(m.enable);
    EXPECT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kFault);
    EXPECT_EQ(rig.backend.read(s), BackendStatus::kFault);
  }
}

TEST(CanHandBackend, LostAndLateStatesAreCounted) {
  Rig rig;
  rig.start();
  HandState s;
  rig.backend.read(s);
  rig.clock.advance(0.0025);  // the host computes for 2.5 cycles
  TorqueCommand c;
  c.finger_count = 5;
  ASSERT_EQ(rig.backend.write(c), BackendStatus::kOk);
  EXPECT_EQ(rig.backend.counters().late_cycles, 1u);
  rig.state(4);  // 1, 2, 3 never came
  ASSERT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kOk);
  EXPECT_EQ(rig.backend.counters().states_lost, 3u);
  rig.backend.read(s);
  EXPECT_EQ(s.sequence, 4u);
  // an incomplete state (one finger missing) is never published
  FingerStateMsg m;
  m.seq = 5;
  m.mode = HandMode::kEnabled;
  Frame frames[3];
  for (int f = 0; f < 4; ++f) {
    m.finger = f;
    encode_state(BusMode::kFd, m, frames);
    rig.hand_end->send(frames[0]);
  }
  EXPECT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kTimeout);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kStaleState);
}

TEST(CanHandBackend, ClassicSequenceNumbersUnwrapAcrossSixteenBits) {
  Rig rig(BusMode::kClassic);
  rig.status(HandMode::kEnabled);
  rig.state(65534);
  rig.backend.start();
  HandState s;
  rig.backend.read(s);
  for (std::uint32_t k = 65535; k < 65540; ++k) {
    rig.state(k & 0xFFFF);
    ASSERT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kOk);
    rig.backend.read(s);
    EXPECT_EQ(s.sequence, k);
  }
  EXPECT_EQ(rig.backend.counters().states_lost, 0u);
  // classic commands: one frame per finger with the same 8-bit sequence number
  TorqueCommand cmd;
  cmd.finger_count = 5;
  rig.drain_hand();
  ASSERT_EQ(rig.backend.write(cmd), BackendStatus::kOk);
  const auto sent = rig.commands();
  ASSERT_EQ(sent.size(), 5u);
  for (int f = 0; f < 5; ++f) {
    EXPECT_EQ(sent[static_cast<std::size_t>(f)].finger, f);
    EXPECT_EQ(sent[static_cast<std::size_t>(f)].seq, sent[0].seq);
  }
}

TEST(CanHandBackend, ClassicRatesBeyondTheBusAreRefused) {
  ManualClock clock;
  VirtualBus bus(clock);
  auto end = bus.connect();
  CanBackendConfig c = default_config(BusMode::kClassic);
  c.rate_hz = 1000;
  EXPECT_THROW(CanHandBackend(default_hand_model(), *end, clock, c), CanError);
  c = default_config(BusMode::kFd);
  c.state_timeout = 0;
  EXPECT_THROW(CanHandBackend(default_hand_model(), *end, clock, c), CanError);
}

TEST(CanHandBackend, MalformedAndUnexpectedFramesAreCountedAndIgnored) {
  Rig rig;
  rig.start();
  HandState before;
  rig.backend.read(before);
  Frame frames[3];
  FingerStateMsg m;
  m.seq = 1;
  m.q = {2.0, 2.0, 2.0};
  encode_state(BusMode::kFd, m, frames);
  Frame bad = frames[0];
  bad.len = 20;  // wrong length
  rig.hand_end->send(bad);
  bad = frames[0];
  bad.data[4] = 200;  // no such mode
  rig.hand_end->send(bad);
  Frame status;
  encode_status(StatusMsg{}, status);
  status.len = 4;
  rig.hand_end->send(status);
  Frame other;
  other.id = 0x555;  // another device
  other.len = 8;
  rig.hand_end->send(other);
  other.id = 0x80000200u;  // an extended identifier
  rig.hand_end->send(other);
  Frame cmd;
  encode_command(BusMode::kFd, CommandMsg{}, cmd);  // another host's command
  rig.hand_end->send(cmd);
  Frame classic[3];
  encode_state(BusMode::kClassic, m, classic);  // the other bus mode
  rig.hand_end->send(classic[0]);
  rig.backend.drain();
  EXPECT_EQ(rig.backend.counters().malformed, 3u);
  EXPECT_EQ(rig.backend.counters().unexpected, 4u);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kNone);
  HandState after;
  EXPECT_EQ(rig.backend.read(after), BackendStatus::kOk);
  EXPECT_EQ(after.sequence, before.sequence);
  EXPECT_EQ(after.q, before.q);
  // the exchange goes on
  TorqueCommand c;
  c.finger_count = 5;
  EXPECT_EQ(rig.backend.write(c), BackendStatus::kOk);
  rig.state(1);
  EXPECT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kOk);
}

TEST(CanHandBackend, BusErrorsAreDecodedAndBusOffStops) {
  Rig rig;
  rig.start();
  Frame e;
  e.error = true;
  e.len = 8;
  e.id = CAN_ERR_CRTL;
  e.data[1] = CAN_ERR_CRTL_RX_WARNING;
  rig.bus_.inject(e);
  e.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  rig.bus_.inject(e);
  rig.backend.drain();
  EXPECT_EQ(rig.backend.counters().error_warning, 1u);
  EXPECT_EQ(rig.backend.counters().error_passive, 1u);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kNone);  // error passive still works
  e = Frame{};
  e.error = true;
  e.len = 8;
  e.id = CAN_ERR_BUSOFF;
  rig.bus_.inject(e);
  rig.backend.drain();
  EXPECT_EQ(rig.backend.counters().bus_off, 1u);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kBusError);
  e.id = CAN_ERR_RESTARTED;
  rig.bus_.inject(e);
  rig.backend.drain();
  EXPECT_EQ(rig.backend.counters().restarted, 1u);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kBusError);  // latched until recover()
  EXPECT_EQ(rig.backend.counters().error_frames, 4u);
  TorqueCommand c;
  c.finger_count = 5;
  c.tau.setConstant(0.1);
  EXPECT_EQ(rig.backend.write(c), BackendStatus::kFault);
}

TEST(CanHandBackend, EmergencyStopsFromEitherSide) {
  Rig rig;
  rig.start();
  EXPECT_EQ(rig.backend.emergency_stop(), BackendStatus::kStopped);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kEmergencyStop);
  Frame f;
  ASSERT_EQ(rig.hand_end->receive(f, 0.0), IoStatus::kOk);
  EXPECT_EQ(classify(f), MessageType::kEmergencyStop);

  Rig other;
  other.start();
  Frame stop;
  encode_stop(StopMsg{StopSource::kHand, StopReason::kOperator, 1}, stop);
  other.hand_end->send(stop);
  HandState s;
  EXPECT_EQ(other.backend.read(s), BackendStatus::kFault);
  EXPECT_EQ(other.backend.fault().code, FaultCode::kEmergencyStop);
  const auto sent = other.commands();
  ASSERT_FALSE(sent.empty());
  EXPECT_FALSE(sent.back().enable);
}

TEST(CanHandBackend, AHandThatGoesLimpEndsTheRun) {
  Rig rig;
  rig.start();
  HandState s;
  rig.backend.read(s);
  HandFaultMsg h;
  h.fault = HandFault::kCommandWatchdog;
  Frame f;
  encode_hand_fault(h, f);
  rig.hand_end->send(f);
  rig.state(1, 0.1, HandMode::kLimp);
  EXPECT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kFault);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kHandFault);
  EXPECT_NE(std::string(rig.backend.fault().message.data()).find("command_watchdog"),
            std::string::npos)
      << rig.backend.fault().message.data();
}

TEST(CanHandBackend, AfterAFaultMotionResumesOnlyFromTheMeasuredState) {
  Rig rig;
  rig.start();
  HandState s;
  rig.backend.read(s);
  EXPECT_EQ(rig.backend.wait_next_cycle(), BackendStatus::kTimeout);
  ASSERT_EQ(rig.backend.fault().code, FaultCode::kStaleState);
  // without an answer, recovery fails and the fault stays
  EXPECT_EQ(rig.backend.recover(), BackendStatus::kFault);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kStaleState);
  // the hand is back, somewhere else than before
  rig.status(HandMode::kEnabled);
  rig.state(9, 0.7);
  ASSERT_EQ(rig.backend.recover(), BackendStatus::kOk);
  EXPECT_EQ(rig.backend.fault().code, FaultCode::kNone);
  rig.drain_hand();
  TorqueCommand c;
  c.finger_count = 5;
  c.tau.setConstant(0.1);
  // a command computed before reading the new state is refused
  EXPECT_NE(rig.backend.write(c), BackendStatus::kOk);
  for (const CommandMsg& m : rig.commands())
    EXPECT_FALSE(m.enable);
  ASSERT_EQ(rig.backend.read(s), BackendStatus::kOk);
  EXPECT_EQ(s.sequence, 9u);
  EXPECT_NEAR(s.q(0, 0), 0.7, 1e-4);
  EXPECT_EQ(rig.backend.write(c), BackendStatus::kOk);
  const auto sent = rig.commands();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_TRUE(sent[0].enable);
}

TEST(CanHandBackend, OpeningCanOnAMachineWithoutCanNamesTheReason) {
  // without CAN in the kernel (or without the interface) this is a CanError, never a crash
  try {
    SocketCanTransport t("graspctl-none0");
    FAIL() << "opened an interface that does not exist";
  } catch (const CanError& e) {
    EXPECT_NE(std::string(e.what()).find("graspctl-none0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SocketCanTransport t(""), CanError);
  EXPECT_THROW(SocketCanTransport t("an-interface-name-far-too-long"), CanError);
}

}  // namespace
}  // namespace graspctl::can
