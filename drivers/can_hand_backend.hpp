#pragma once
//! CanHandBackend: the real hand over CAN (docs/can-protocol.md), as a HandBackend. The hand
//! paces the cycle: wait_next_cycle() returns when the hand's next complete state has arrived.
//! A host-side watchdog stops everything when no fresh state comes within the state deadline:
//! it commands zero torque with the motors off and reports kStaleState. Bus errors, hand faults
//! and emergency stops latch a fault the same way. After any fault, motion resumes only through
//! recover() and only from a freshly measured state.

#include <cstdint>
#include <memory>
#include <string>

#include "controller/hand_backend.hpp"
#include "drivers/can_protocol.hpp"
#include "drivers/clock.hpp"
#include "drivers/transport.hpp"

namespace graspctl::can {

//! How the host talks to the hand.
struct CanBackendConfig {
  BusMode bus = BusMode::kFd;    //!< CAN FD at 1 kHz, or classic CAN at a lower rate
  double rate_hz = 1000.0;       //!< the hand's cycle rate [Hz]
  double state_timeout = 0.005;  //!< host watchdog: longest wait for a fresh state [s]
  double connect_timeout = 1.0;  //!< longest wait for the hand to answer start() [s]
  BitTiming timing;              //!< bit rates, for the bus load figure
};

//! Defaults for a bus mode: FD 1 kHz with a 5 ms watchdog, classic 200 Hz with 25 ms.
CanBackendConfig default_config(BusMode bus) noexcept;

//! What the backend counted since it started.
struct CanCounters {
  std::uint64_t frames_rx = 0;       //!< every frame received
  std::uint64_t frames_tx = 0;       //!< every frame sent
  std::uint64_t send_failures = 0;   //!< frames the transport refused or timed out on
  std::uint64_t states = 0;          //!< complete hand states received
  std::uint64_t states_lost = 0;     //!< hand states missed (gaps in the sequence numbers)
  std::uint64_t malformed = 0;       //!< frames of a known identifier with a bad payload
  std::uint64_t unexpected = 0;      //!< frames this host has no use for (ignored)
  std::uint64_t late_cycles = 0;     //!< cycles the host took longer than a period to answer
  std::uint64_t commands = 0;        //!< torque commands sent
  std::uint64_t clamped = 0;         //!< joint torques clamped to their limits
  std::uint64_t error_frames = 0;    //!< error frames from the CAN controller
  std::uint64_t error_warning = 0;   //!< of which: error warning level reached
  std::uint64_t error_passive = 0;   //!< of which: error passive
  std::uint64_t bus_off = 0;         //!< of which: bus-off
  std::uint64_t restarted = 0;       //!< of which: controller restarted
  std::uint64_t watchdog_trips = 0;  //!< host watchdog expiries
  std::uint64_t rx_dropped = 0;      //!< frames the receive queue dropped
  double bus_time = 0.0;             //!< time the counted frames occupied the bus [s]
};

//! The SocketCAN driver of the hand.
class CanHandBackend final : public HandBackend {
 public:
  //! Drives model's hand through transport, timed by clock. Both must outlive the backend.
  CanHandBackend(const HandModel& model, Transport& transport, Clock& clock,
                 CanBackendConfig config);
  //! The same, owning its transport (and a steady clock).
  CanHandBackend(const HandModel& model, std::unique_ptr<Transport> transport,
                 CanBackendConfig config);
  //! Sends zero torque and a disable.
  ~CanHandBackend() override;

  //! Set-up: enables the hand and waits for its status and first complete state. Throws
  //! CanError when it does not answer within connect_timeout or answers in another bus mode.
  void start();

  const HandModel& model() const noexcept override { return model_; }
  double cycle_period() const noexcept override { return period_; }
  //! The latest measured state (also after a fault: it is what motion resumes from).
  BackendStatus read(HandState& out) noexcept override;
  //! Clamps and sends a torque command; after a fault sends zero torque instead.
  BackendStatus write(const TorqueCommand& command) noexcept override;
  //! Waits for the hand's next complete state, at most until the watchdog deadline.
  BackendStatus wait_next_cycle() noexcept override;
  FaultReport fault() const noexcept override { return fault_; }

  //! Emergency stop: sends the stop frame and latches kEmergencyStop.
  BackendStatus emergency_stop() noexcept;
  //! Orderly stop: zero torque, motors off, hand disabled.
  BackendStatus stop() noexcept;
  //! Clears a latched fault: clears and re-enables the hand and waits (up to connect_timeout)
  //! for its fresh state. Commands are refused until read() has returned that state.
  BackendStatus recover() noexcept;

  const CanCounters& counters() const noexcept { return counters_; }
  //! Fraction of the bus time the counted frames took since start() [-].
  double bus_load() const noexcept;
  //! What the hand last said about itself.
  HandMode hand_mode() const noexcept { return hand_mode_; }
  //! Host time at which the latest complete state arrived [s] (on the backend's clock).
  double last_state_time() const noexcept { return last_state_time_; }
  //! The backend's configuration.
  const CanBackendConfig& config() const noexcept { return config_; }
  //! True when a status frame has arrived.
  bool status_seen() const noexcept { return status_seen_; }
  const StatusMsg& last_status() const noexcept { return status_; }
  //! Processes one received frame (exposed for tests and tools).
  void process(const Frame& frame) noexcept;
  //! Handles every frame waiting in the transport now; returns how many.
  int drain() noexcept;

 private:
  void init();
  void send(const Frame& frame) noexcept;
  void send_control(ControlOp op) noexcept;
  void send_safe_command() noexcept;
  void latch(FaultCode code, const char* message) noexcept;
  void on_state(const FingerStateMsg& msg) noexcept;
  template <class Done>
  bool wait_until(double deadline, Done done) noexcept;
  bool fresh() const noexcept { return have_latest_ && latest_seq_ > read_seq_; }

  const HandModel& model_;
  std::unique_ptr<Transport> owned_transport_;
  std::unique_ptr<Clock> owned_clock_;
  Transport& transport_;
  Clock& clock_;
  CanBackendConfig config_;
  double period_;
  int fingers_;

  // the state being assembled from its frames, and the latest complete one
  HandState pending_;
  std::uint64_t pending_seq_ = 0;
  std::uint8_t pending_parts_[kMaxFingers] = {};
  HandState latest_;
  bool have_latest_ = false;
  bool have_pending_ = false;
  std::uint64_t latest_seq_ = 0;  // unwrapped hand cycle counter of latest_
  std::uint64_t read_seq_ = 0;    // the one read() last returned
  bool have_raw_ = false;
  std::uint32_t raw_last_ = 0;    // last raw (32- or 16-bit) counter, for unwrapping
  std::uint64_t ext_last_ = 0;    // its unwrapped value
  bool awaiting_read_ = false;    // after recover(): commands wait for a fresh read()
  double last_state_time_ = 0.0;  // host time the latest state completed [s]
  double start_time_ = 0.0;
  double read_time_ = 0.0;  // host time of the last read() [s]

  TorqueCommand command_;  // the command being sent, clamped (no allocation)
  std::uint32_t command_seq_ = 0;
  std::uint32_t control_token_ = 0;
  HandMode hand_mode_ = HandMode::kDisabled;
  StatusMsg status_;
  bool status_seen_ = false;
  bool running_ = false;
  FaultReport fault_;
  CanCounters counters_;
};

//! Opens "can:IFACE" (or "IFACE") with the SocketCAN transport, for campaigns and commands;
//! throws CanError when the interface cannot be opened.
std::unique_ptr<CanHandBackend> open_can_backend(const std::string& spec, const HandModel& model,
                                                 CanBackendConfig config);

}  // namespace graspctl::can
