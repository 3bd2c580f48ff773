#include "drivers/can_protocol.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

#include <algorithm>
#include <cmath>

namespace graspctl::can {
namespace {

// all multi-byte fields are little-endian
void put_u16(Frame& f, int at, std::uint16_t v) noexcept {
  f.data[static_cast<std::size_t>(at)] = static_cast<std::uint8_t>(v & 0xFFu);
  f.data[static_cast<std::size_t>(at) + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(Frame& f, int at, std::uint32_t v) noexcept {
  for (std::size_t i = 0; i < 4; ++i) {
    f.data[static_cast<std::size_t>(at) + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
  }
}
void put_i16(Frame& f, int at, std::int16_t v) noexcept {
  put_u16(f, at, static_cast<std::uint16_t>(v));
}
std::uint16_t get_u16(const Frame& f, int at) noexcept {
  return static_cast<std::uint16_t>(f.data[static_cast<std::size_t>(at)] |
                                    (f.data[static_cast<std::size_t>(at) + 1] << 8));
}
std::uint32_t get_u32(const Frame& f, int at) noexcept {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    v |= static_cast<std::uint32_t>(f.data[static_cast<std::size_t>(at) + i]) << (8 * i);
  }
  return v;
}
std::int16_t get_i16(const Frame& f, int at) noexcept {
  return static_cast<std::int16_t>(get_u16(f, at));
}

void start(Frame& f, std::uint32_t frame_id, int len, bool fd) noexcept {
  f = Frame{};
  f.id = frame_id;
  f.len = static_cast<std::uint8_t>(len);
  f.fd = fd;
  f.brs = fd;
}

void put_triple(Frame& f, int at, const std::array<double, kDofPerFinger>& v, double scale,
                bool& saturated) noexcept {
  for (int j = 0; j < kDofPerFinger; ++j) {
    put_i16(f, at + 2 * j, to_fixed(v[static_cast<std::size_t>(j)], scale, saturated));
  }
}
void get_triple(const Frame& f, int at, std::array<double, kDofPerFinger>& v,
                double scale) noexcept {
  for (int j = 0; j < kDofPerFinger; ++j) {
    v[static_cast<std::size_t>(j)] = get_i16(f, at + 2 * j) * scale;
  }
}

bool is_std(const Frame& f) noexcept {
  return !f.error && f.id <= CAN_SFF_MASK;
}

}  // namespace

std::int16_t to_fixed(double value, double scale, bool& saturated) noexcept {
  if (!std::isfinite(value)) {
    saturated = true;
    return 0;
  }
  const double raw = std::round(value / scale);
  if (raw > 32767.0) {
    saturated = true;
    return 32767;
  }
  if (raw < -32768.0) {
    saturated = true;
    return -32768;
  }
  return static_cast<std::int16_t>(raw);
}

MessageType classify(const Frame& f) noexcept {
  if (f.error) return MessageType::kBusError;
  if (!is_std(f)) return MessageType::kUnknown;
  const std::uint32_t i = f.id;
  if (i == id::kEmergencyStop) return MessageType::kEmergencyStop;
  if (i == id::kHandFault) return MessageType::kHandFault;
  if (i == id::kControl) return MessageType::kControl;
  if (i == id::kCommandFd) return MessageType::kCommandFd;
  if (i >= id::kCommandClassic && i < id::kCommandClassic + kMaxFingers) {
    return MessageType::kCommandClassic;
  }
  if (i >= id::kStateFd && i < id::kStateFd + kMaxFingers) return MessageType::kStateFd;
  if (i >= id::kStateClassic && i < id::kStateClassic + 4 * kMaxFingers && (i & 3u) != 3u) {
    return MessageType::kStateClassic;
  }
  if (i == id::kStatus) return MessageType::kStatus;
  return MessageType::kUnknown;
}

int encode_state(BusMode bus, const FingerStateMsg& m, Frame* out) noexcept {
  bool saturated = false;
  const int finger = std::clamp(m.finger, 0, kMaxFingers - 1);
  if (bus == BusMode::kFd) {
    Frame& f = out[0];
    start(f, id::kStateFd + static_cast<std::uint32_t>(finger), kStateFdLength, true);
    put_u32(f, 0, m.seq);
    f.data[4] = static_cast<std::uint8_t>(m.mode);
    put_triple(f, 6, m.q, kPositionScale, saturated);
    put_triple(f, 12, m.dq, kVelocityScale, saturated);
    put_triple(f, 18, m.tau, kTorqueScale, saturated);
    f.data[5] = static_cast<std::uint8_t>(m.flags | (saturated ? kStateFlagSaturated : 0));
    return 1;
  }
  const std::array<double, kDofPerFinger>* parts[3] = {&m.q, &m.dq, &m.tau};
  const double scales[3] = {kPositionScale, kVelocityScale, kTorqueScale};
  for (int k = 0; k < 3; ++k) {
    Frame& f = out[k];
    start(f, id::kStateClassic + static_cast<std::uint32_t>(4 * finger + k), kClassicLength, false);
    put_triple(f, 0, *parts[k], scales[k], saturated);
    put_u16(f, 6, static_cast<std::uint16_t>(m.seq & 0xFFFFu));
  }
  return 3;
}

DecodeStatus decode_state(const Frame& f, FingerStateMsg& out) noexcept {
  const MessageType type = classify(f);
  if (type == MessageType::kStateFd) {
    if (!f.fd) return DecodeStatus::kWrongFormat;
    if (f.len != kStateFdLength) return DecodeStatus::kWrongLength;
    if (f.data[4] >= kHandModeCount) return DecodeStatus::kBadField;
    FingerStateMsg m;
    m.finger = static_cast<int>(f.id - id::kStateFd);
    m.seq = get_u32(f, 0);
    m.mode = static_cast<HandMode>(f.data[4]);
    m.flags = f.data[5];
    m.parts = kAllParts;
    get_triple(f, 6, m.q, kPositionScale);
    get_triple(f, 12, m.dq, kVelocityScale);
    get_triple(f, 18, m.tau, kTorqueScale);
    out = m;
    return DecodeStatus::kOk;
  }
  if (type == MessageType::kStateClassic) {
    if (f.fd) return DecodeStatus::kWrongFormat;
    if (f.len != kClassicLength) return DecodeStatus::kWrongLength;
    const std::uint32_t rel = f.id - id::kStateClassic;
    const int part = static_cast<int>(rel & 3u);
    FingerStateMsg m = out;  // classic parts fill in one third each
    m.finger = static_cast<int>(rel / 4);
    m.seq = get_u16(f, 6);
    m.flags = 0;
    if (part == 0) {
      get_triple(f, 0, m.q, kPositionScale);
      m.parts = kPartPosition;
    } else if (part == 1) {
      get_triple(f, 0, m.dq, kVelocityScale);
      m.parts = kPartVelocity;
    } else {
      get_triple(f, 0, m.tau, kTorqueScale);
      m.parts = kPartTorque;
    }
    out = m;
    return DecodeStatus::kOk;
  }
  return DecodeStatus::kWrongType;
}

void encode_command(BusMode bus, const CommandMsg& m, Frame& f) noexcept {
  bool saturated = false;
  bool finite = true;
  const int n = std::clamp(m.finger_count, 0, kMaxFingers);
  if (bus == BusMode::kFd) {
    for (int i = 0; i < n; ++i) {
      for (double t : m.tau[static_cast<std::size_t>(i)])
        finite = finite && std::isfinite(t);
    }
    start(f, id::kCommandFd, kCommandFdLength, true);
    put_u32(f, 0, m.seq);
    f.data[4] = (m.enable && finite) ? kCommandFlagEnable : 0;
    f.data[5] = static_cast<std::uint8_t>(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        const double t =
            finite ? m.tau[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] : 0.0;
        put_i16(f, 8 + 2 * (kDofPerFinger * i + j), to_fixed(t, kTorqueScale, saturated));
      }
    }
    return;
  }
  const int finger = std::clamp(m.finger, 0, kMaxFingers - 1);
  const auto& tau = m.tau[0];
  for (double t : tau)
    finite = finite && std::isfinite(t);
  start(f, id::kCommandClassic + static_cast<std::uint32_t>(finger), kClassicLength, false);
  for (int j = 0; j < kDofPerFinger; ++j) {
    const double t = finite ? tau[static_cast<std::size_t>(j)] : 0.0;
    put_i16(f, 2 * j, to_fixed(t, kTorqueScale, saturated));
  }
  f.data[6] = static_cast<std::uint8_t>(m.seq & 0xFFu);
  f.data[7] = (m.enable && finite) ? kCommandFlagEnable : 0;
}

DecodeStatus decode_command(const Frame& f, CommandMsg& out) noexcept {
  const MessageType type = classify(f);
  if (type == MessageType::kCommandFd) {
    if (!f.fd) return DecodeStatus::kWrongFormat;
    if (f.len != kCommandFdLength) return DecodeStatus::kWrongLength;
    if (f.data[5] > kMaxFingers || (f.data[4] & ~kCommandFlagEnable) != 0) {
      return DecodeStatus::kBadField;
    }
    CommandMsg m;
    m.seq = get_u32(f, 0);
    m.enable = (f.data[4] & kCommandFlagEnable) != 0;
    m.finger_count = f.data[5];
    for (int i = 0; i < m.finger_count; ++i) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        m.tau[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] =
            get_i16(f, 8 + 2 * (kDofPerFinger * i + j)) * kTorqueScale;
      }
    }
    out = m;
    return DecodeStatus::kOk;
  }
  if (type == MessageType::kCommandClassic) {
    if (f.fd) return DecodeStatus::kWrongFormat;
    if (f.len != kClassicLength) return DecodeStatus::kWrongLength;
    if ((f.data[7] & ~kCommandFlagEnable) != 0) return DecodeStatus::kBadField;
    CommandMsg m;
    m.finger = static_cast<int>(f.id - id::kCommandClassic);
    m.finger_count = 1;
    m.seq = f.data[6];
    m.enable = (f.data[7] & kCommandFlagEnable) != 0;
    get_triple(f, 0, m.tau[0], kTorqueScale);
    out = m;
    return DecodeStatus::kOk;
  }
  return DecodeStatus::kWrongType;
}

void encode_control(const ControlMsg& m, Frame& f) noexcept {
  start(f, id::kControl, kControlLength, false);
  f.data[0] = static_cast<std::uint8_t>(m.op);
  put_u32(f, 4, m.token);
}

DecodeStatus decode_control(const Frame& f, ControlMsg& out) noexcept {
  if (classify(f) != MessageType::kControl) return DecodeStatus::kWrongType;
  if (f.len != kControlLength) return DecodeStatus::kWrongLength;
  const std::uint8_t op = f.data[0];
  if (op < 1 || op > 3) return DecodeStatus::kBadField;
  out.op = static_cast<ControlOp>(op);
  out.token = get_u32(f, 4);
  return DecodeStatus::kOk;
}

void encode_status(const StatusMsg& m, Frame& f) noexcept {
  start(f, id::kStatus, kClassicLength, false);
  f.data[0] = static_cast<std::uint8_t>(m.mode);
  f.data[1] = static_cast<std::uint8_t>(m.last_fault);
  f.data[2] = m.version;
  f.data[3] = static_cast<std::uint8_t>(m.bus);
  put_u16(f, 4, m.command_timeout_ms);
  put_u16(f, 6, m.rate_hz);
}

DecodeStatus decode_status(const Frame& f, StatusMsg& out) noexcept {
  if (classify(f) != MessageType::kStatus) return DecodeStatus::kWrongType;
  if (f.len != kClassicLength) return DecodeStatus::kWrongLength;
  if (f.data[0] >= kHandModeCount || f.data[1] > 4 || f.data[3] > 1) {
    return DecodeStatus::kBadField;
  }
  out.mode = static_cast<HandMode>(f.data[0]);
  out.last_fault = static_cast<HandFault>(f.data[1]);
  out.version = f.data[2];
  out.bus = static_cast<BusMode>(f.data[3]);
  out.command_timeout_ms = get_u16(f, 4);
  out.rate_hz = get_u16(f, 6);
  return DecodeStatus::kOk;
}

void encode_stop(const StopMsg& m, Frame& f) noexcept {
  start(f, id::kEmergencyStop, kClassicLength, false);
  f.data[0] = static_cast<std::uint8_t>(m.source);
  f.data[1] = static_cast<std::uint8_t>(m.reason);
  put_u32(f, 4, m.counter);
}

DecodeStatus decode_stop(const Frame& f, StopMsg& out) noexcept {
  if (classify(f) != MessageType::kEmergencyStop) return DecodeStatus::kWrongType;
  // an emergency stop is honoured whatever its payload: only its identifier counts
  out = StopMsg{};
  if (f.len >= 2) {
    out.source = f.data[0] == 1 ? StopSource::kHand : StopSource::kHost;
    out.reason = f.data[1] <= 2 ? static_cast<StopReason>(f.data[1]) : StopReason::kOperator;
  }
  if (f.len >= 8) out.counter = get_u32(f, 4);
  return f.len == kClassicLength ? DecodeStatus::kOk : DecodeStatus::kWrongLength;
}

void encode_hand_fault(const HandFaultMsg& m, Frame& f) noexcept {
  start(f, id::kHandFault, kClassicLength, false);
  f.data[0] = static_cast<std::uint8_t>(m.fault);
  f.data[1] = m.finger;
  put_u32(f, 4, m.seq);
}

DecodeStatus decode_hand_fault(const Frame& f, HandFaultMsg& out) noexcept {
  if (classify(f) != MessageType::kHandFault) return DecodeStatus::kWrongType;
  if (f.len != kClassicLength) return DecodeStatus::kWrongLength;
  if (f.data[0] > 4) return DecodeStatus::kBadField;
  out.fault = static_cast<HandFault>(f.data[0]);
  out.finger = f.data[1];
  out.seq = get_u32(f, 4);
  return DecodeStatus::kOk;
}

DecodeStatus decode_bus_error(const Frame& f, BusErrorInfo& out) noexcept {
  if (!f.error) return DecodeStatus::kWrongType;
  BusErrorInfo e;
  const std::uint32_t cls = f.id & CAN_ERR_MASK;
  e.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0;
  e.lost_arbitration = (cls & CAN_ERR_LOSTARB) != 0;
  e.protocol = (cls & (CAN_ERR_PROT | CAN_ERR_BUSERROR)) != 0;
  e.ack = (cls & CAN_ERR_ACK) != 0;
  e.bus_off = (cls & CAN_ERR_BUSOFF) != 0;
  e.restarted = (cls & CAN_ERR_RESTARTED) != 0;
  if (cls & CAN_ERR_CRTL) {
    const std::uint8_t c = f.data[1];
    e.warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    e.error_passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    e.rx_overflow = (c & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
  }
  if (cls & CAN_ERR_CNT) {
    e.tx_errors = f.data[6];
    e.rx_errors = f.data[7];
  }
  out = e;
  return DecodeStatus::kOk;
}

int classic_frame_bits(int n) noexcept {
  n = std::clamp(n, 0, kMaxClassicPayload);
  // SOF, 11-bit id, RTR, IDE, r0, DLC, data, 15-bit CRC: the part that is bit-stuffed
  const int stuffed = 1 + 11 + 1 + 1 + 1 + 4 + 8 * n + 15;
  // worst case: one stuff bit after every four bits after the first
  const int stuff = (stuffed - 1) / 4;
  // CRC delimiter, ACK slot, ACK delimiter, end of frame, interframe space
  return stuffed + stuff + 1 + 1 + 1 + 7 + 3;
}

void fd_frame_bits(int n, int& nominal_bits, int& data_bits) noexcept {
  n = std::clamp(n, 0, kMaxFdPayload);
  // nominal rate: SOF, 11-bit id, RRS, IDE, FDF, res, BRS (stuffed), then CRC delimiter,
  // ACK slot, ACK delimiter, end of frame, interframe space
  const int arbitration = 1 + 11 + 1 + 1 + 1 + 1 + 1;
  nominal_bits = arbitration + (arbitration - 1) / 4 + 1 + 1 + 1 + 7 + 3;
  // data rate: ESI, DLC, data (dynamically stuffed), then the stuff count (4 bits) and the CRC
  // (17 bits up to 16 bytes, 21 beyond) with a fixed stuff bit before and after every 4 bits
  const int dynamic = 1 + 4 + 8 * n;
  const int crc = n <= 16 ? 17 : 21;
  const int fixed_stuff = (4 + crc + 3) / 4;
  data_bits = dynamic + dynamic / 4 + 4 + crc + fixed_stuff;
}

double frame_time(const Frame& f, const BitTiming& t) noexcept {
  if (f.fd) {
    int nominal = 0;
    int data = 0;
    fd_frame_bits(f.len, nominal, data);
    return nominal / t.nominal_bps + data / (f.brs ? t.data_bps : t.nominal_bps);
  }
  return classic_frame_bits(f.len) / t.nominal_bps;
}

const char* to_string(MessageType type) noexcept {
  switch (type) {
    case MessageType::kUnknown:
      return "unknown";
    case MessageType::kEmergencyStop:
      return "emergency_stop";
    case MessageType::kHandFault:
      return "hand_fault";
    case MessageType::kControl:
      return "control";
    case MessageType::kCommandFd:
      return "command_fd";
    case MessageType::kCommandClassic:
      return "command_classic";
    case MessageType::kStateFd:
      return "state_fd";
    case MessageType::kStateClassic:
      return "state_classic";
    case MessageType::kStatus:
      return "status";
    case MessageType::kBusError:
      return "bus_error";
  }
  return "unknown";
}

const char* to_string(HandMode mode) noexcept {
  switch (mode) {
    case HandMode::kDisabled:
      return "disabled";
    case HandMode::kEnabled:
      return "enabled";
    case HandMode::kLimp:
      return "limp";
    case HandMode::kEstop:
      return "emergency_stop";
    case HandMode::kFault:
      return "fault";
  }
  return "unknown";
}

const char* to_string(HandFault fault) noexcept {
  switch (fault) {
    case HandFault::kNone:
      return "none";
    case HandFault::kCommandWatchdog:
      return "command_watchdog";
    case HandFault::kEmergencyStop:
      return "emergency_stop";
    case HandFault::kSensor:
      return "sensor";
    case HandFault::kBadCommand:
      return "bad_command";
  }
  return "unknown";
}

const char* to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kWrongType:
      return "wrong_type";
    case DecodeStatus::kWrongLength:
      return "wrong_length";
    case DecodeStatus::kWrongFormat:
      return "wrong_format";
    case DecodeStatus::kBadField:
      return "bad_field";
  }
  return "unknown";
}

void put_torques(const TorqueCommand& command, int fingers, CommandMsg& msg) noexcept {
  for (int i = 0; i < fingers; ++i)
    for (int j = 0; j < kDofPerFinger; ++j)
      msg.tau[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = command.tau(j, i);
}

void take_torques(const CommandMsg& msg, int fingers, TorqueCommand& command) noexcept {
  for (int i = 0; i < fingers; ++i)
    for (int j = 0; j < kDofPerFinger; ++j)
      command.tau(j, i) = msg.tau[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
}

}  // namespace graspctl::can
