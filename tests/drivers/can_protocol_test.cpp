// The hand's CAN protocol: encode/decode round trips over seeded random payloads, scaling and
// saturation, malformed frames, error frames, and the bus-load arithmetic of docs/can-protocol.md.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include <cmath>
#include <random>

#include "drivers/can_protocol.hpp"

namespace graspctl::can {
namespace {

constexpr int kCases = 5000;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

FingerStateMsg random_state(std::mt19937_64& rng) {
  FingerStateMsg m;
  m.seq = static_cast<std::uint32_t>(rng());
  m.mode = static_cast<HandMode>(rng() % kHandModeCount);
  m.finger = static_cast<int>(rng() % kMaxFingers);
  for (int j = 0; j < kDofPerFinger; ++j) {
    const auto k = static_cast<std::size_t>(j);
    m.q[k] = uniform(rng, -3.2, 3.2);
    m.dq[k] = uniform(rng, -32.0, 32.0);
    m.tau[k] = uniform(rng, -3.2, 3.2);
  }
  return m;
}

TEST(CanProtocol, FdStateRoundTripsWithinHalfAScaleStep) {
  std::mt19937_64 rng(801);
  for (int c = 0; c < kCases; ++c) {
    const FingerStateMsg in = random_state(rng);
    Frame frames[3];
    ASSERT_EQ(encode_state(BusMode::kFd, in, frames), 1);
    EXPECT_EQ(frames[0].id, id::kStateFd + static_cast<std::uint32_t>(in.finger));
    EXPECT_EQ(frames[0].len, kStateFdLength);
    EXPECT_TRUE(frames[0].fd);
    FingerStateMsg out;
    ASSERT_EQ(decode_state(frames[0], out), DecodeStatus::kOk);
    EXPECT_EQ(out.seq, in.seq);
    EXPECT_EQ(out.mode, in.mode);
    EXPECT_EQ(out.finger, in.finger);
    EXPECT_EQ(out.parts, kAllParts);
    EXPECT_EQ(out.flags & kStateFlagSaturated, 0);
    for (int j = 0; j < kDofPerFinger; ++j) {
      const auto k = static_cast<std::size_t>(j);
      EXPECT_NEAR(out.q[k], in.q[k], kPositionScale / 2 + 1e-12);
      EXPECT_NEAR(out.dq[k], in.dq[k], kVelocityScale / 2 + 1e-12);
      EXPECT_NEAR(out.tau[k], in.tau[k], kTorqueScale / 2 + 1e-12);
    }
    // decoding what was decoded and encoded again is exact
    Frame again[3];
    encode_state(BusMode::kFd, out, again);
    EXPECT_EQ(again[0].data, frames[0].data);
  }
}

TEST(CanProtocol, ClassicStateRoundTripsPartByPart) {
  std::mt19937_64 rng(802);
  for (int c = 0; c < kCases; ++c) {
    const FingerStateMsg in = random_state(rng);
    Frame frames[3];
    ASSERT_EQ(encode_state(BusMode::kClassic, in, frames), 3);
    FingerStateMsg out;
    std::uint8_t parts = 0;
    for (const Frame& f : frames) {
      EXPECT_FALSE(f.fd);
      EXPECT_EQ(f.len, kClassicLength);
      ASSERT_EQ(decode_state(f, out), DecodeStatus::kOk);
      parts = static_cast<std::uint8_t>(parts | out.parts);
      EXPECT_EQ(out.seq, in.seq & 0xFFFFu);
      EXPECT_EQ(out.finger, in.finger);
    }
    EXPECT_EQ(parts, kAllParts);
    for (int j = 0; j < kDofPerFinger; ++j) {
      const auto k = static_cast<std::size_t>(j);
      EXPECT_NEAR(out.q[k], in.q[k], kPositionScale / 2 + 1e-12);
      EXPECT_NEAR(out.dq[k], in.dq[k], kVelocityScale / 2 + 1e-12);
      EXPECT_NEAR(out.tau[k], in.tau[k], kTorqueScale / 2 + 1e-12);
    }
  }
}

TEST(CanProtocol, CommandsRoundTripOnBothBuses) {
  std::mt19937_64 rng(803);
  for (int c = 0; c < kCases; ++c) {
    CommandMsg in;
    in.seq = static_cast<std::uint32_t>(rng());
    in.enable = (rng() & 1) != 0;
    in.finger_count = static_cast<int>(rng() % (kMaxFingers + 1));
    for (auto& finger : in.tau) {
      for (double& t : finger)
        t = uniform(rng, -3.2, 3.2);
    }
    Frame f;
    encode_command(BusMode::kFd, in, f);
    EXPECT_EQ(f.len, kCommandFdLength);
    CommandMsg out;
    ASSERT_EQ(decode_command(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.seq, in.seq);
    EXPECT_EQ(out.enable, in.enable);
    ASSERT_EQ(out.finger_count, in.finger_count);
    for (int i = 0; i < kMaxFingers; ++i) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        const auto a = static_cast<std::size_t>(i);
        const auto b = static_cast<std::size_t>(j);
        // fingers not carried decode as zero
        const double expected = i < in.finger_count ? in.tau[a][b] : 0.0;
        EXPECT_NEAR(out.tau[a][b], expected, kTorqueScale / 2 + 1e-12);
      }
    }
    CommandMsg one = in;
    one.finger = static_cast<int>(rng() % kMaxFingers);
    encode_command(BusMode::kClassic, one, f);
    EXPECT_EQ(f.id, id::kCommandClassic + static_cast<std::uint32_t>(one.finger));
    ASSERT_EQ(decode_command(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.seq, in.seq & 0xFFu);
    EXPECT_EQ(out.finger, one.finger);
    EXPECT_EQ(out.enable, in.enable);
    for (int j = 0; j < kDofPerFinger; ++j) {
      EXPECT_NEAR(out.tau[0][static_cast<std::size_t>(j)], in.tau[0][static_cast<std::size_t>(j)],
                  kTorqueScale / 2 + 1e-12);
    }
  }
}

TEST(CanProtocol, SmallFramesRoundTrip) {
  std::mt19937_64 rng(804);
  for (int c = 0; c < 1000; ++c) {
    Frame f;
    const ControlMsg control{static_cast<ControlOp>(1 + rng() % 3),
                             static_cast<std::uint32_t>(rng())};
    encode_control(control, f);
    ControlMsg control_out;
    ASSERT_EQ(decode_control(f, control_out), DecodeStatus::kOk);
    EXPECT_EQ(control_out.op, control.op);
    EXPECT_EQ(control_out.token, control.token);

    StatusMsg status;
    status.mode = static_cast<HandMode>(rng() % kHandModeCount);
    status.last_fault = static_cast<HandFault>(rng() % 5);
    status.bus = static_cast<BusMode>(rng() % 2);
    status.command_timeout_ms = static_cast<std::uint16_t>(rng());
    status.rate_hz = static_cast<std::uint16_t>(rng());
    encode_status(status, f);
    StatusMsg status_out;
    ASSERT_EQ(decode_status(f, status_out), DecodeStatus::kOk);
    EXPECT_EQ(status_out.mode, status.mode);
    EXPECT_EQ(status_out.last_fault, status.last_fault);
    EXPECT_EQ(status_out.bus, status.bus);
    EXPECT_EQ(status_out.version, kProtocolVersion);
    EXPECT_EQ(status_out.command_timeout_ms, status.command_timeout_ms);
    EXPECT_EQ(status_out.rate_hz, status.rate_hz);

    const StopMsg stop{static_cast<StopSource>(rng() % 2), static_cast<StopReason>(rng() % 3),
                       static_cast<std::uint32_t>(rng())};
    encode_stop(stop, f);
    EXPECT_EQ(f.id, 0u);  // the highest priority on the bus
    StopMsg stop_out;
    ASSERT_EQ(decode_stop(f, stop_out), DecodeStatus::kOk);
    EXPECT_EQ(stop_out.source, stop.source);
    EXPECT_EQ(stop_out.reason, stop.reason);
    EXPECT_EQ(stop_out.counter, stop.counter);

    HandFaultMsg fault;
    fault.fault = static_cast<HandFault>(rng() % 5);
    fault.finger = static_cast<std::uint8_t>(rng());
    fault.seq = static_cast<std::uint32_t>(rng());
    encode_hand_fault(fault, f);
    HandFaultMsg fault_out;
    ASSERT_EQ(decode_hand_fault(f, fault_out), DecodeStatus::kOk);
    EXPECT_EQ(fault_out.fault, fault.fault);
    EXPECT_EQ(fault_out.finger, fault.finger);
    EXPECT_EQ(fault_out.seq, fault.seq);
  }
}

TEST(CanProtocol, ValuesBeyondTheirFieldSaturateAndSaySo) {
  FingerStateMsg in;
  in.q = {4.0, -5.0, 0.5};
  in.dq = {std::nan(""), 0.0, 0.0};
  Frame frames[3];
  encode_state(BusMode::kFd, in, frames);
  FingerStateMsg out;
  ASSERT_EQ(decode_state(frames[0], out), DecodeStatus::kOk);
  EXPECT_NE(out.flags & kStateFlagSaturated, 0);
  EXPECT_NEAR(out.q[0], 3.2767, 1e-9);
  EXPECT_NEAR(out.q[1], -3.2768, 1e-9);
  EXPECT_NEAR(out.q[2], 0.5, 1e-9);
  EXPECT_EQ(out.dq[0], 0.0);

  // a non-finite torque is never sent: zero, and the command is disabled
  CommandMsg cmd;
  cmd.finger_count = 2;
  cmd.tau[1][2] = std::numeric_limits<double>::infinity();
  cmd.tau[0][0] = 0.3;
  Frame f;
  encode_command(BusMode::kFd, cmd, f);
  CommandMsg back;
  ASSERT_EQ(decode_command(f, back), DecodeStatus::kOk);
  EXPECT_FALSE(back.enable);
  EXPECT_EQ(back.tau[1][2], 0.0);
  EXPECT_EQ(back.tau[0][0], 0.0);
}

TEST(CanProtocol, MalformedFramesAreRefusedWithTheReason) {
  Frame frames[3];
  encode_state(BusMode::kFd, FingerStateMsg{}, frames);
  FingerStateMsg out;
  out.seq = 77;
  Frame short_frame = frames[0];
  short_frame.len = 16;
  EXPECT_EQ(decode_state(short_frame, out), DecodeStatus::kWrongLength);
  Frame classic = frames[0];
  classic.fd = false;
  EXPECT_EQ(decode_state(classic, out), DecodeStatus::kWrongFormat);
  Frame bad_mode = frames[0];
  bad_mode.data[4] = 9;
  EXPECT_EQ(decode_state(bad_mode, out), DecodeStatus::kBadField);
  EXPECT_EQ(out.seq, 77u);  // left alone

  Frame cmd;
  encode_command(BusMode::kFd, CommandMsg{}, cmd);
  Frame too_many = cmd;
  too_many.data[5] = 6;
  CommandMsg c;
  EXPECT_EQ(decode_command(too_many, c), DecodeStatus::kBadField);
  Frame odd_flags = cmd;
  odd_flags.data[4] = 0x80;
  EXPECT_EQ(decode_command(odd_flags, c), DecodeStatus::kBadField);
  EXPECT_EQ(decode_state(cmd, out), DecodeStatus::kWrongType);

  Frame control;
  encode_control(ControlMsg{ControlOp::kEnable, 1}, control);
  control.data[0] = 7;
  ControlMsg cm;
  EXPECT_EQ(decode_control(control, cm), DecodeStatus::kBadField);

  Frame unknown;
  unknown.id = 0x555;
  EXPECT_EQ(classify(unknown), MessageType::kUnknown);
  unknown.id = 0x303;  // part 3 of a classic state does not exist
  EXPECT_EQ(classify(unknown), MessageType::kUnknown);
  unknown.id = 0x205;  // a sixth finger does not exist
  EXPECT_EQ(classify(unknown), MessageType::kUnknown);
  unknown.id = 0x80000200u;  // an extended identifier
  EXPECT_EQ(classify(unknown), MessageType::kUnknown);

  // an emergency stop of the wrong length still stops: it is classified, and says its length
  Frame stop;
  stop.id = id::kEmergencyStop;
  stop.len = 0;
  StopMsg sm;
  EXPECT_EQ(classify(stop), MessageType::kEmergencyStop);
  EXPECT_EQ(decode_stop(stop, sm), DecodeStatus::kWrongLength);
}

TEST(CanProtocol, ErrorFramesAreDecoded) {
  Frame f;
  f.error = true;
  f.len = CAN_ERR_DLC;
  f.id = CAN_ERR_CRTL | CAN_ERR_CNT;
  f.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  f.data[6] = 130;
  f.data[7] = 5;
  BusErrorInfo e;
  ASSERT_EQ(decode_bus_error(f, e), DecodeStatus::kOk);
  EXPECT_TRUE(e.error_passive);
  EXPECT_FALSE(e.bus_off);
  EXPECT_FALSE(e.warning);
  EXPECT_EQ(e.tx_errors, 130);
  EXPECT_EQ(e.rx_errors, 5);

  f.id = CAN_ERR_CRTL;
  f.data[1] = CAN_ERR_CRTL_RX_WARNING;
  ASSERT_EQ(decode_bus_error(f, e), DecodeStatus::kOk);
  EXPECT_TRUE(e.warning);
  EXPECT_FALSE(e.error_passive);

  f.id = CAN_ERR_BUSOFF;
  ASSERT_EQ(decode_bus_error(f, e), DecodeStatus::kOk);
  EXPECT_TRUE(e.bus_off);
  EXPECT_FALSE(e.restarted);

  f.id = CAN_ERR_RESTARTED;
  ASSERT_EQ(decode_bus_error(f, e), DecodeStatus::kOk);
  EXPECT_TRUE(e.restarted);
  EXPECT_FALSE(e.bus_off);

  f.id = CAN_ERR_ACK | CAN_ERR_PROT;
  ASSERT_EQ(decode_bus_error(f, e), DecodeStatus::kOk);
  EXPECT_TRUE(e.ack);
  EXPECT_TRUE(e.protocol);
  EXPECT_EQ(classify(f), MessageType::kBusError);

  Frame data;
  EXPECT_EQ(decode_bus_error(data, e), DecodeStatus::kWrongType);
}

TEST(CanProtocol, FrameLengthsMatchTheDocumentedArithmetic) {
  EXPECT_EQ(classic_frame_bits(8), 135);
  EXPECT_EQ(classic_frame_bits(0), 34 + 8 + 13);
  int nominal = 0;
  int data = 0;
  fd_frame_bits(kStateFdLength, nominal, data);
  EXPECT_EQ(nominal, 34);
  EXPECT_EQ(data, 278);
  fd_frame_bits(kCommandFdLength, nominal, data);
  EXPECT_EQ(data, 518);
  // longer payloads never take less time
  int last = 0;
  for (int n = 0; n <= 64; ++n) {
    fd_frame_bits(n, nominal, data);
    EXPECT_GE(data, last);
    last = data;
  }

  const BitTiming timing;  // 1 Mbit/s and 5 Mbit/s
  Frame frames[3];
  encode_state(BusMode::kFd, FingerStateMsg{}, frames);
  EXPECT_NEAR(frame_time(frames[0], timing), 89.6e-6, 1e-9);
  Frame cmd;
  encode_command(BusMode::kFd, CommandMsg{}, cmd);
  EXPECT_NEAR(frame_time(cmd, timing), 137.6e-6, 1e-9);
  // the FD cycle of a five-finger hand at 1 kHz: 58.6 % of the bus
  EXPECT_NEAR((5 * frame_time(frames[0], timing) + frame_time(cmd, timing)) * 1000.0, 0.5856, 1e-6);
  // classic CAN at 200 Hz: 20 frames of 135 bits, 54 %
  encode_state(BusMode::kClassic, FingerStateMsg{}, frames);
  EXPECT_NEAR(20 * frame_time(frames[0], timing) * 200.0, 0.54, 1e-9);
}

TEST(CanProtocol, FdLengths) {
  EXPECT_EQ(fd_length_for(0), 0);
  EXPECT_EQ(fd_length_for(8), 8);
  EXPECT_EQ(fd_length_for(9), 12);
  EXPECT_EQ(fd_length_for(38), 48);
  EXPECT_EQ(fd_length_for(64), 64);
  EXPECT_EQ(fd_length_for(65), 0);
  EXPECT_TRUE(is_valid_fd_length(24));
  EXPECT_FALSE(is_valid_fd_length(25));
}

}  // namespace
}  // namespace graspctl::can
