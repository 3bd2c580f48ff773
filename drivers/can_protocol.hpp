#pragma once
//! The CAN protocol of the hand (docs/can-protocol.md is its specification): identifiers,
//! payload layouts, scaling, and the encoders and decoders. Encoding and decoding never allocate
//! and never throw; decoders return a status and leave their output alone unless it is kOk.

#include <array>
#include <cstdint>

#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"
#include "drivers/can_frame.hpp"

namespace graspctl::can {

//! Version of the protocol, sent in every status frame.
inline constexpr std::uint8_t kProtocolVersion = 1;

//! Which frames carry the cyclic traffic.
enum class BusMode : std::uint8_t {
  kFd = 0,       //!< CAN FD: one command frame and one state frame per finger per cycle
  kClassic = 1,  //!< classic CAN: one command frame and three state frames per finger per cycle
};

//! The 11-bit identifiers. A lower identifier wins arbitration: the emergency stop first.
namespace id {
inline constexpr std::uint32_t kEmergencyStop = 0x000;   //!< either direction, 8 bytes
inline constexpr std::uint32_t kHandFault = 0x010;       //!< hand to host, 8 bytes
inline constexpr std::uint32_t kControl = 0x040;         //!< host to hand, 8 bytes
inline constexpr std::uint32_t kCommandFd = 0x100;       //!< host to hand, CAN FD, 48 bytes
inline constexpr std::uint32_t kCommandClassic = 0x110;  //!< + finger, host to hand, 8 bytes
inline constexpr std::uint32_t kStateFd = 0x200;  //!< + finger, hand to host, CAN FD, 24 bytes
inline constexpr std::uint32_t kStateClassic =
    0x300;                                       //!< + 4 * finger + part, hand to host, 8 bytes
inline constexpr std::uint32_t kStatus = 0x700;  //!< hand to host, 8 bytes, 10 Hz and on change
}  // namespace id

//! Payload lengths [bytes].
inline constexpr int kControlLength = 8;
inline constexpr int kCommandFdLength = 48;
inline constexpr int kStateFdLength = 24;
inline constexpr int kClassicLength = 8;

//! Scaling of the fixed-point fields: physical value = raw * scale.
inline constexpr double kPositionScale = 1e-4;  //!< [rad] per count (int16: +-3.2767 rad)
inline constexpr double kVelocityScale = 1e-3;  //!< [rad/s] per count (int16: +-32.767 rad/s)
inline constexpr double kTorqueScale = 1e-4;    //!< [Nm] per count (int16: +-3.2767 Nm)

//! What the hand is doing, as it reports it.
enum class HandMode : std::uint8_t {
  kDisabled = 0,  //!< motors off, waiting for an enable
  kEnabled = 1,   //!< motors follow the torque commands
  kLimp = 2,      //!< its watchdog saw no fresh command in time: motors off until re-enabled
  kEstop = 3,     //!< emergency stop: motors off until the stop is cleared
  kFault = 4,     //!< a fault of its own: motors off until cleared
};
inline constexpr int kHandModeCount = 5;

//! Faults the hand reports in a hand fault frame and in its status frames.
enum class HandFault : std::uint8_t {
  kNone = 0,
  kCommandWatchdog = 1,  //!< no fresh command within the command deadline
  kEmergencyStop = 2,    //!< an emergency stop frame arrived (or its own button)
  kSensor = 3,           //!< a joint sensor reading was not valid
  kBadCommand = 4,       //!< a command it could not use (wrong finger count, not finite)
};

//! Operations of a control frame.
enum class ControlOp : std::uint8_t { kEnable = 1, kDisable = 2, kClear = 3 };

//! Who sent an emergency stop, and why.
enum class StopSource : std::uint8_t { kHost = 0, kHand = 1 };
enum class StopReason : std::uint8_t { kOperator = 0, kWatchdog = 1, kFault = 2 };

//! Parts of a finger's state; an FD state frame carries all three, a classic one a single part.
enum StatePart : std::uint8_t { kPartPosition = 1, kPartVelocity = 2, kPartTorque = 4 };
inline constexpr std::uint8_t kAllParts = kPartPosition | kPartVelocity | kPartTorque;

//! State flag bits.
inline constexpr std::uint8_t kStateFlagSaturated = 0x01;  //!< a value was beyond its field
inline constexpr std::uint8_t kCommandFlagEnable = 0x01;   //!< apply the torques (else limp)

//! One finger's measured state, in SI units.
struct FingerStateMsg {
  std::uint32_t seq = 0;                    //!< the hand's cycle counter (16 bits on classic CAN)
  HandMode mode = HandMode::kDisabled;      //!< FD only; classic frames leave it alone
  std::uint8_t flags = 0;                   //!< kStateFlag* bits
  int finger = 0;                           //!< finger index, 0..kMaxFingers-1
  std::uint8_t parts = kAllParts;           //!< which of q, dq, tau are valid
  std::array<double, kDofPerFinger> q{};    //!< joint positions [rad] (3)
  std::array<double, kDofPerFinger> dq{};   //!< joint velocities [rad/s] (3)
  std::array<double, kDofPerFinger> tau{};  //!< joint torque sensor readings [Nm] (3)
};

//! A torque command for the whole hand (FD) or one finger of it (classic).
struct CommandMsg {
  std::uint32_t seq = 0;  //!< the host's command counter (8 bits on classic CAN)
  bool enable = true;     //!< false: motors limp for this cycle
  int finger_count = 0;   //!< fingers carried (FD); classic frames carry one
  int finger = 0;         //!< classic: which finger this frame is for
  //! commanded torques [Nm] (3 x kMaxFingers); classic uses column 0
  std::array<std::array<double, kDofPerFinger>, kMaxFingers> tau{};
};

//! A control frame: enable, disable, clear a stop or fault.
struct ControlMsg {
  ControlOp op = ControlOp::kDisable;
  std::uint32_t token = 0;  //!< echoed in the next status frame
};

//! The hand's status (heartbeat) frame.
struct StatusMsg {
  HandMode mode = HandMode::kDisabled;
  HandFault last_fault = HandFault::kNone;
  std::uint8_t version = kProtocolVersion;
  BusMode bus = BusMode::kFd;
  std::uint16_t command_timeout_ms = 0;  //!< the hand's command watchdog deadline [ms]
  std::uint16_t rate_hz = 0;             //!< the hand's cycle rate [Hz]
};

//! An emergency stop frame.
struct StopMsg {
  StopSource source = StopSource::kHost;
  StopReason reason = StopReason::kOperator;
  std::uint32_t counter = 0;
};

//! A hand fault frame.
struct HandFaultMsg {
  HandFault fault = HandFault::kNone;
  std::uint8_t finger = 0xFF;  //!< the finger concerned, 0xFF: the whole hand
  std::uint32_t seq = 0;       //!< the hand's cycle counter when it happened
};

//! What a frame is, judged from its identifier alone.
enum class MessageType : std::uint8_t {
  kUnknown = 0,
  kEmergencyStop,
  kHandFault,
  kControl,
  kCommandFd,
  kCommandClassic,
  kStateFd,
  kStateClassic,
  kStatus,
  kBusError,  //!< an error frame from the CAN controller
};
MessageType classify(const Frame& frame) noexcept;
const char* to_string(MessageType type) noexcept;
const char* to_string(HandMode mode) noexcept;
const char* to_string(HandFault fault) noexcept;

//! Result of decoding a frame.
enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kWrongType,    //!< the identifier is not the one this decoder reads
  kWrongLength,  //!< the payload length does not match the layout
  kWrongFormat,  //!< CAN FD where classic was expected or the other way round
  kBadField,     //!< a field holds a value the layout does not allow
};
const char* to_string(DecodeStatus status) noexcept;

//! Raw count for value at scale, rounded, saturated to int16; sets saturated when it had to clip.
std::int16_t to_fixed(double value, double scale, bool& saturated) noexcept;

//! Encoders write complete frames. encode_state writes 1 frame (FD) or 3 (classic, one per
//! part) into out (room for 3) and returns how many.
int encode_state(BusMode bus, const FingerStateMsg& msg, Frame* out) noexcept;
//! FD: one frame for all fingers; classic: the frame for msg.finger. Non-finite torques are sent
//! as zero and the command disabled.
void encode_command(BusMode bus, const CommandMsg& msg, Frame& out) noexcept;

//! Copies the torques of the first `fingers` fingers of a command into a message's tau (finger i
//! to row i); the other rows are left as they are.
void put_torques(const TorqueCommand& command, int fingers, CommandMsg& msg) noexcept;
//! Copies the torques of the first `fingers` fingers of a message into a command's tau; the other
//! columns are left as they are.
void take_torques(const CommandMsg& msg, int fingers, TorqueCommand& command) noexcept;
void encode_control(const ControlMsg& msg, Frame& out) noexcept;
void encode_status(const StatusMsg& msg, Frame& out) noexcept;
void encode_stop(const StopMsg& msg, Frame& out) noexcept;
void encode_hand_fault(const HandFaultMsg& msg, Frame& out) noexcept;

DecodeStatus decode_state(const Frame& frame, FingerStateMsg& out) noexcept;
DecodeStatus decode_command(const Frame& frame, CommandMsg& out) noexcept;
DecodeStatus decode_control(const Frame& frame, ControlMsg& out) noexcept;
DecodeStatus decode_status(const Frame& frame, StatusMsg& out) noexcept;
DecodeStatus decode_stop(const Frame& frame, StopMsg& out) noexcept;
DecodeStatus decode_hand_fault(const Frame& frame, HandFaultMsg& out) noexcept;

//! What a CAN controller's error frame says (SocketCAN error classes, linux/can/error.h).
struct BusErrorInfo {
  bool warning = false;        //!< an error counter reached the warning level (96)
  bool error_passive = false;  //!< an error counter reached 128: error passive
  bool bus_off = false;        //!< the transmit error counter passed 255: bus-off
  bool restarted = false;      //!< the controller was restarted after bus-off
  bool tx_timeout = false;     //!< a frame could not be sent in time
  bool lost_arbitration = false;
  bool protocol = false;       //!< a protocol violation (bit, form, stuff error)
  bool ack = false;            //!< no acknowledgement (nobody else on the bus)
  bool rx_overflow = false;    //!< the controller's receive buffer overflowed
  std::uint8_t tx_errors = 0;  //!< transmit error counter, when reported
  std::uint8_t rx_errors = 0;  //!< receive error counter, when reported
};
//! Decodes an error frame; kWrongType if frame is not one.
DecodeStatus decode_bus_error(const Frame& frame, BusErrorInfo& out) noexcept;

//! Bit rates of a bus, for the load arithmetic.
struct BitTiming {
  double nominal_bps = 1e6;  //!< arbitration (and classic) bit rate [bit/s]
  double data_bps = 5e6;     //!< CAN FD data phase bit rate [bit/s]
};

//! Time a frame occupies the bus [s], with worst-case bit stuffing, the interframe space
//! included (docs/can-protocol.md, "Bus load").
double frame_time(const Frame& frame, const BitTiming& timing) noexcept;
//! Bits of a classic frame with n data bytes, worst-case stuffing and interframe space included.
int classic_frame_bits(int n) noexcept;
//! Bits of an FD frame with n data bytes: split into the nominal-rate and data-rate parts.
void fd_frame_bits(int n, int& nominal_bits, int& data_bits) noexcept;

}  // namespace graspctl::can
