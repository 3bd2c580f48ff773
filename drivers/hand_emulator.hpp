#pragma once
//! The hand emulator: serves any HandBackend (the simulated hand in practice) on a CAN bus with
//! the hand's protocol (docs/can-protocol.md), as the real hand's electronics would. It streams
//! the state every cycle, applies the latest fresh torque command, answers control frames, and
//! has its own watchdog: with no fresh command for command_timeout, its motors go limp and it
//! says so (a hand fault frame, a status frame and a log line).

#include <atomic>
#include <cstdint>
#include <functional>

#include "controller/hand_backend.hpp"
#include "drivers/can_protocol.hpp"
#include "drivers/clock.hpp"
#include "drivers/transport.hpp"

namespace graspctl::can {

//! How the emulator runs.
struct EmulatorConfig {
  BusMode bus = BusMode::kFd;
  double rate_hz = 1000.0;         //!< cycle rate [Hz]
  double command_timeout = 0.020;  //!< hand watchdog: longest gap between fresh commands [s]
  double status_period = 0.100;    //!< heartbeat (status frame) period [s]
  //! false: free-running at rate_hz, like the real hand. true: one hand cycle per fresh
  //! command, so that a slow machine (an emulated one) still replays a trial exactly.
  bool lockstep = false;
};

//! What the emulator counted.
struct EmulatorCounters {
  std::uint64_t cycles = 0;  //!< hand cycles run (states sent)
  std::uint64_t frames_rx = 0;
  std::uint64_t frames_tx = 0;
  std::uint64_t commands = 0;        //!< fresh complete commands received
  std::uint64_t commands_lost = 0;   //!< gaps in the command sequence numbers
  std::uint64_t malformed = 0;       //!< frames of a known identifier with a bad payload
  std::uint64_t unexpected = 0;      //!< frames the hand has no use for (ignored)
  std::uint64_t watchdog_trips = 0;  //!< times the motors went limp for want of commands
  std::uint64_t stops = 0;           //!< emergency stops received
  std::uint64_t hand_faults = 0;     //!< faults of the served hand (a blown-up simulation)
};

//! Serves one hand on one bus. Not thread-safe: one thread runs it (stop may be set from any).
class HandEmulator {
 public:
  //! Log receives one line per event (mode changes, watchdog, faults), without a newline.
  using Log = std::function<void(const char* line)>;
  //! hand, transport and clock must outlive the emulator.
  HandEmulator(HandBackend& hand, Transport& transport, Clock& clock, EmulatorConfig config,
               Log log = {});

  //! Serves until stop is true; the motors are limp when it returns, and it falls silent
  //! (no goodbye frame: the host's watchdog sees it go, as it would see a hand lose power).
  void run(const std::atomic<bool>& stop) noexcept;
  //! Handles every frame already received, then checks the watchdog.
  void poll() noexcept;
  //! One hand cycle: applies the command (or limp motors), steps the hand, sends its state.
  void cycle() noexcept;
  //! Handles one frame.
  void process(const Frame& frame) noexcept;
  //! Fires the watchdog when it is due; true when it fired now.
  bool check_watchdog() noexcept;

  HandMode mode() const noexcept { return mode_; }
  HandFault last_fault() const noexcept { return last_fault_; }
  const EmulatorCounters& counters() const noexcept { return counters_; }
  //! Hand cycle counter (the sequence number of the last state sent).
  std::uint32_t state_seq() const noexcept { return seq_; }
  //! The served hand's own fault code (HandBackend::fault(); kNumerical for a simulation that
  //! blew up) when a fault of the served hand first ended the enabled mode, else kNone. The
  //! protocol carries such a fault as HandFault::kSensor; this tells the host's side, where it
  //! knows the hand behind the bus, what it was. Readable from any thread: it is set before the
  //! fault frame goes out.
  FaultCode served_fault() const noexcept { return served_fault_.load(std::memory_order_acquire); }

 private:
  void send(const Frame& frame) noexcept;
  void send_status() noexcept;
  void send_state() noexcept;
  void set_mode(HandMode mode, HandFault fault, const char* why) noexcept;
  void limp_motors() noexcept;
  void on_command(const CommandMsg& msg) noexcept;
  void say(const char* line) noexcept;

  HandBackend& hand_;
  Transport& transport_;
  Clock& clock_;
  EmulatorConfig config_;
  Log log_;
  double period_;
  int fingers_;

  HandMode mode_ = HandMode::kDisabled;
  HandFault last_fault_ = HandFault::kNone;
  std::uint32_t seq_ = 0;
  HandState state_;
  TorqueCommand command_;  // the latest fresh command, clamped
  bool have_command_ = false;
  bool fresh_ = false;  // a fresh command has arrived since the last cycle
  std::uint32_t last_command_seq_ = 0;
  double last_command_time_ = 0.0;  // [s]
  double next_status_ = 0.0;        // [s]
  bool state_requested_ = false;    // lockstep: send the current state without a step
  // classic CAN: the command being assembled from its per-finger frames
  std::uint8_t classic_seq_ = 0;
  std::uint8_t classic_mask_ = 0;
  bool classic_enable_ = true;
  TorqueCommand classic_;
  EmulatorCounters counters_;
  std::atomic<FaultCode> served_fault_{FaultCode::kNone};
};

}  // namespace graspctl::can
