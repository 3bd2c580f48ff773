// The hand emulator on the virtual bus: control frames, commands reaching the motors (clamped),
// its command watchdog, emergency stops, malformed frames; then the emulator and the driver
// together, in two threads, through a run that the emulator's silence ends.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can_hand_backend.hpp"
#include "drivers/hand_emulator.hpp"
#include "drivers/virtual_bus.hpp"
#include "protocol/data_files.hpp"
#include "tests/drivers/test_hand.hpp"

namespace graspctl::can {
namespace {

struct EmuRig {
  explicit EmuRig(BusMode bus = BusMode::kFd)
      : hand(default_hand_model()),
        bus_(clock),
        host_end(bus_.connect()),
        hand_end(bus_.connect()),
        emulator(hand, *hand_end, clock, config_for(bus),
                 [this](const char* line) { log.emplace_back(line); }) {}

  static EmulatorConfig config_for(BusMode bus) {
    EmulatorConfig c;
    c.bus = bus;
    return c;
  }
  void control(ControlOp op) {
    Frame f;
    encode_control(ControlMsg{op, 1}, f);
    host_end->send(f);
    emulator.poll();
  }
  void command(std::uint32_t seq, double tau, bool enable = true) {
    CommandMsg m;
    m.seq = seq;
    m.enable = enable;
    m.finger_count = 5;
    for (auto& finger : m.tau)
      finger.fill(tau);
    Frame f;
    encode_command(BusMode::kFd, m, f);
    host_end->send(f);
  }
  // what the emulator sent since the last call, by type
  std::vector<Frame> sent(MessageType type) {
    std::vector<Frame> out;
    Frame f;
    while (host_end->receive(f, 0.0) == IoStatus::kOk) {
      if (classify(f) == type) out.push_back(f);
    }
    return out;
  }

  ManualClock clock;
  test::TestHand hand;
  VirtualBus bus_;
  std::unique_ptr<VirtualEndpoint> host_end;
  std::unique_ptr<VirtualEndpoint> hand_end;
  std::vector<std::string> log;
  HandEmulator emulator;
};

TEST(HandEmulator, EnablesAndAppliesFreshCommandsClamped) {
  EmuRig rig;
  EXPECT_EQ(rig.emulator.mode(), HandMode::kDisabled);
  rig.emulator.cycle();
  EXPECT_FALSE(rig.hand.last_command().enabled);  // disabled: motors off
  rig.control(ControlOp::kEnable);
  EXPECT_EQ(rig.emulator.mode(), HandMode::kEnabled);
  const auto status = rig.sent(MessageType::kStatus);
  ASSERT_FALSE(status.empty());
  StatusMsg s;
  ASSERT_EQ(decode_status(status.back(), s), DecodeStatus::kOk);
  EXPECT_EQ(s.mode, HandMode::kEnabled);
  EXPECT_EQ(s.command_timeout_ms, 20);
  EXPECT_EQ(s.rate_hz, 1000);

  rig.command(1, 2.5);  // beyond every limit
  rig.emulator.poll();
  rig.emulator.cycle();
  const TorqueCommand& applied = rig.hand.last_command();
  EXPECT_TRUE(applied.enabled);
  const HandModel& model = default_hand_model();
  for (int f = 0; f < 5; ++f) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_DOUBLE_EQ(applied.tau(j, f),
                       model.finger(f).joints[static_cast<std::size_t>(j)].max_torque);
    }
  }
  // the state it sends is the hand's, one frame per finger, with the cycle counter
  const auto states = rig.sent(MessageType::kStateFd);
  ASSERT_EQ(states.size(), 5u);
  FingerStateMsg m;
  ASSERT_EQ(decode_state(states[2], m), DecodeStatus::kOk);
  EXPECT_EQ(m.seq, 2u);
  EXPECT_EQ(m.mode, HandMode::kEnabled);
  EXPECT_NEAR(m.q[1], rig.hand.state().q(1, 2), kPositionScale);
  EXPECT_NEAR(m.tau[0], rig.hand.state().tau(0, 2), kTorqueScale);

  // a repeated sequence number is not a fresh command
  rig.command(1, 0.0);
  rig.emulator.poll();
  EXPECT_EQ(rig.emulator.counters().commands, 1u);
  rig.command(5, 0.0);
  rig.emulator.poll();
  EXPECT_EQ(rig.emulator.counters().commands_lost, 3u);
}

TEST(HandEmulator, WatchdogMakesTheMotorsLimpWithinItsDeadline) {
  EmuRig rig;
  rig.control(ControlOp::kEnable);
  rig.command(1, 0.2);
  rig.emulator.poll();
  const double last_command = rig.clock.now();
  double fired_at = -1;
  for (int k = 0; k < 100 && fired_at < 0; ++k) {
    rig.clock.advance(0.001);
    rig.emulator.cycle();
    if (rig.emulator.mode() == HandMode::kLimp) fired_at = rig.clock.now();
    if (fired_at < 0) {
      EXPECT_TRUE(rig.hand.last_command().enabled);
    }
  }
  ASSERT_GT(fired_at, 0) << "the watchdog never fired";
  // no earlier than the deadline, no later than one cycle after it
  EXPECT_GT(fired_at - last_command, 0.020);
  EXPECT_LE(fired_at - last_command, 0.020 + 0.001 + 1e-9);
  EXPECT_FALSE(rig.hand.last_command().enabled);
  EXPECT_EQ(rig.emulator.last_fault(), HandFault::kCommandWatchdog);
  EXPECT_EQ(rig.emulator.counters().watchdog_trips, 1u);
  // it says so: on the bus and in its log
  const auto faults = rig.sent(MessageType::kHandFault);
  ASSERT_EQ(faults.size(), 1u);
  HandFaultMsg h;
  ASSERT_EQ(decode_hand_fault(faults[0], h), DecodeStatus::kOk);
  EXPECT_EQ(h.fault, HandFault::kCommandWatchdog);
  ASSERT_FALSE(rig.log.empty());
  EXPECT_NE(rig.log.back().find("motors limp"), std::string::npos) << rig.log.back();
  // fresh commands alone do not move a limp hand: it needs an enable
  rig.command(2, 0.2);
  rig.emulator.poll();
  rig.emulator.cycle();
  EXPECT_FALSE(rig.hand.last_command().enabled);
  rig.control(ControlOp::kEnable);
  rig.command(3, 0.2);
  rig.emulator.poll();
  rig.emulator.cycle();
  EXPECT_TRUE(rig.hand.last_command().enabled);
}

TEST(HandEmulator, EmergencyStopHoldsUntilCleared) {
  EmuRig rig;
  rig.control(ControlOp::kEnable);
  Frame stop;
  encode_stop(StopMsg{}, stop);
  rig.host_end->send(stop);
  rig.emulator.poll();
  EXPECT_EQ(rig.emulator.mode(), HandMode::kEstop);
  rig.control(ControlOp::kEnable);
  EXPECT_EQ(rig.emulator.mode(), HandMode::kEstop);  // refused
  rig.control(ControlOp::kClear);
  EXPECT_EQ(rig.emulator.mode(), HandMode::kDisabled);
  rig.control(ControlOp::kEnable);
  EXPECT_EQ(rig.emulator.mode(), HandMode::kEnabled);
  EXPECT_EQ(rig.emulator.counters().stops, 1u);
}

TEST(HandEmulator, MalformedAndUnexpectedFramesAreCountedAndIgnored) {
  EmuRig rig;
  rig.control(ControlOp::kEnable);
  Frame f;
  CommandMsg m;
  m.finger_count = 5;
  m.seq = 1;
  encode_command(BusMode::kFd, m, f);
  f.len = 32;
  rig.host_end->send(f);  // wrong length
  encode_command(BusMode::kClassic, m, f);
  rig.host_end->send(f);  // the other bus mode
  f = Frame{};
  f.id = 0x6AB;
  rig.host_end->send(f);  // another device
  encode_control(ControlMsg{ControlOp::kEnable, 1}, f);
  f.data[0] = 99;
  rig.host_end->send(f);  // no such operation
  rig.emulator.poll();
  EXPECT_EQ(rig.emulator.counters().malformed, 2u);
  EXPECT_EQ(rig.emulator.counters().unexpected, 2u);
  EXPECT_EQ(rig.emulator.counters().commands, 0u);
  EXPECT_EQ(rig.emulator.mode(), HandMode::kEnabled);
}

TEST(HandEmulator, ABlownUpHandIsReportedAsAFault) {
  EmuRig rig;
  rig.hand.blow_up_at(3);
  rig.control(ControlOp::kEnable);
  for (std::uint32_t k = 1; k <= 4; ++k) {
    rig.command(k, 0.1);
    rig.emulator.poll();
    rig.emulator.cycle();
  }
  EXPECT_EQ(rig.emulator.mode(), HandMode::kFault);
  EXPECT_EQ(rig.emulator.last_fault(), HandFault::kSensor);
  EXPECT_FALSE(rig.hand.last_command().enabled);
}

TEST(HandEmulator, ClassicCommandsApplyOnceEveryFingerArrived) {
  EmuRig rig(BusMode::kClassic);
  rig.control(ControlOp::kEnable);
  CommandMsg m;
  m.seq = 7;
  m.finger_count = 1;
  m.tau[0] = {0.1, 0.2, 0.3};
  Frame f;
  for (int finger = 0; finger < 4; ++finger) {
    m.finger = finger;
    encode_command(BusMode::kClassic, m, f);
    rig.host_end->send(f);
  }
  rig.emulator.poll();
  EXPECT_EQ(rig.emulator.counters().commands, 0u);
  m.finger = 4;
  encode_command(BusMode::kClassic, m, f);
  rig.host_end->send(f);
  rig.emulator.poll();
  EXPECT_EQ(rig.emulator.counters().commands, 1u);
  rig.emulator.cycle();
  EXPECT_NEAR(rig.hand.last_command().tau(2, 4), 0.3, 1e-4);
  EXPECT_EQ(rig.sent(MessageType::kStateClassic).size(), 15u);
}

// a closed loop through driver, bus and emulator; returns the status that ended it
struct LoopResult {
  int cycles = 0;
  BackendStatus ended = BackendStatus::kOk;
};
LoopResult run_loop(CanHandBackend& backend, int max_cycles, const std::atomic<bool>* silence,
                    int silence_at) {
  LoopResult r;
  HandState s;
  for (; r.cycles < max_cycles; ++r.cycles) {
    if (silence != nullptr && r.cycles == silence_at) {
      const_cast<std::atomic<bool>*>(silence)->store(true);
    }
    BackendStatus st = backend.read(s);
    if (st != BackendStatus::kOk) {
      r.ended = st;
      break;
    }
    // joint PD towards 0.3 rad on every joint
    TorqueCommand cmd;
    cmd.finger_count = s.finger_count;
    cmd.tau.leftCols(s.finger_count) = 5.0 * (0.3 - s.q.leftCols(s.finger_count).array()).matrix() -
                                       1.0 * s.dq.leftCols(s.finger_count);
    st = backend.write(cmd);
    if (st == BackendStatus::kOk) st = backend.wait_next_cycle();
    if (st != BackendStatus::kOk) {
      r.ended = st;
      break;
    }
  }
  return r;
}

TEST(HandEmulator, DriverAndEmulatorRunTogetherUntilTheEmulatorFallsSilent) {
  for (const bool lockstep : {true, false}) {
    SteadyClock clock;
    VirtualBus bus(clock);
    auto host_end = bus.connect();
    auto hand_end = bus.connect();
    test::TestHand hand(default_hand_model());
    EmulatorConfig ec;
    ec.lockstep = lockstep;
    ec.command_timeout = 0.5;  // a loaded test machine must not trip it
    HandEmulator emulator(hand, *hand_end, clock, ec);
    std::atomic<bool> stop{false};
    std::thread serve([&] { emulator.run(stop); });

    CanBackendConfig bc;
    bc.state_timeout = 0.2;
    CanHandBackend backend(default_hand_model(), *host_end, clock, bc);
    backend.start();
    const LoopResult r = run_loop(backend, 300, &stop, 200);
    serve.join();
    // it ran until the emulator went away, and the watchdog ended it
    EXPECT_GE(r.cycles, 200) << "lockstep " << lockstep;
    EXPECT_LT(r.cycles, 300);
    EXPECT_EQ(r.ended, BackendStatus::kTimeout);
    EXPECT_EQ(backend.fault().code, FaultCode::kStaleState);
    // the test hand moved towards the target under the commands it was sent
    EXPECT_GT(hand.state().q(1, 1), 0.01) << "lockstep " << lockstep;
    EXPECT_EQ(backend.counters().malformed, 0u);
    if (lockstep) {
      EXPECT_EQ(backend.counters().states_lost, 0u);
      EXPECT_EQ(emulator.counters().commands_lost, 0u);
      // in lockstep the hand went through exactly what an in-process loop gives, up to the
      // quantisation of the frames
      test::TestHand reference(default_hand_model());
      HandState s;
      for (std::uint64_t k = 0; k < emulator.counters().cycles; ++k) {
        reference.read(s);
        TorqueCommand cmd;
        cmd.finger_count = s.finger_count;
        cmd.tau.leftCols(s.finger_count) =
            5.0 * (0.3 - s.q.leftCols(s.finger_count).array()).matrix() -
            1.0 * s.dq.leftCols(s.finger_count);
        clamp_to_limits(reference.model(), cmd);
        reference.write(cmd);
        reference.wait_next_cycle();
      }
      EXPECT_LT((reference.state().q - hand.state().q).cwiseAbs().maxCoeff(), 1e-4);
      EXPECT_GT(emulator.counters().cycles, 199u);
    }
  }
}

}  // namespace
}  // namespace graspctl::can
