#pragma once
// A CAN link under faults, in simulated time: the hand emulator (free-running, serving a test
// hand), the host's CanHandBackend and a node that keeps the bus full of garbage, on one
// VirtualBus, one ManualClock and one thread. Whenever the host waits for a frame, the bench runs
// what the other nodes do until then (the hand's cycles, the garbage, the fault), so every frame
// arrives at its time and every deadline is checked at the nanosecond. The bus does not arbitrate:
// "full load" means the frames on it would take the whole of the bus's time.

#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "controller/hand_backend.hpp"
#include "controller/hand_model.hpp"
#include "drivers/can_hand_backend.hpp"
#include "drivers/can_protocol.hpp"
#include "drivers/clock.hpp"
#include "drivers/hand_emulator.hpp"
#include "drivers/virtual_bus.hpp"
#include "tests/drivers/test_hand.hpp"

namespace graspctl::can::test {

//! What goes wrong, from the host's point of view.
enum class Fault {
  kSilence,  //!< the hand falls silent (power lost, cable off)
  kFrozen,   //!< the hand's loop freezes: it repeats its last state frames and its heartbeat
  kBusOff,   //!< the host's CAN controller goes bus-off
};
const char* to_string(Fault fault) noexcept;

//! A frame no node of the protocol sends: an unknown or extended identifier, or a known one
//! with a payload of the wrong length. Never an emergency stop (honoured whatever its payload).
Frame garbage_frame(std::mt19937_64& rng, BusMode bus);

//! One command the host sent, when.
struct SentCommand {
  std::int64_t t_ns = 0;
  CommandMsg msg;
  bool zero = false;  //!< disabled, every torque zero
};

//! The bench. Times are integer nanoseconds on the bench's clock.
class FaultBench {
 public:
  FaultBench(std::uint64_t seed, BusMode bus, bool flood);
  //! The host first: its goodbye (zero torque, disable) still goes through the bench.
  ~FaultBench();

  CanHandBackend& host() { return *host_; }
  HandEmulator& emulator() { return *emulator_; }
  graspctl::test::TestHand& hand() { return hand_; }
  const CanBackendConfig& config() const { return config_; }
  std::int64_t now_ns() const;
  std::int64_t period_ns() const { return period_ns_; }

  //! Starts the fault at t_ns (the next event at or after it).
  void fault_at(Fault fault, std::int64_t t_ns);
  //! Ends the fault now: the hand cycles again, or the controller restarted after bus-off.
  void end_fault();
  //! The host stops talking (its process died): from now on it sends nothing.
  void silence_host() { host_silent_ = true; }
  //! Runs the other nodes until t_ns, the host doing nothing meanwhile.
  void run_until(std::int64_t t_ns);

  //! Time of the hand's last state before the fault began [ns].
  std::int64_t last_state_before_fault() const { return last_state_before_fault_; }
  std::int64_t fault_began() const { return fault_began_; }
  //! Time of the last fresh command the hand received before it went limp, and of going limp.
  std::int64_t last_command_before_limp() const { return last_command_before_limp_; }
  std::int64_t went_limp() const { return went_limp_; }
  const std::vector<SentCommand>& sent() const { return sent_; }
  std::uint64_t garbage_sent() const { return garbage_sent_; }
  std::uint64_t garbage_to_host() const { return garbage_to_host_; }
  //! Bus time of every frame on the bus, divided by the time elapsed [-].
  double bus_load();
  //! The same, when the fault began.
  double load_at_fault() const { return load_at_fault_; }

  // what the host's transport does (BenchTransport forwards here)
  IoStatus host_send(const Frame& frame, double timeout) noexcept;
  IoStatus host_receive(Frame& out, double timeout) noexcept;
  std::uint64_t host_dropped() const noexcept { return host_end_->dropped(); }

 private:
  std::int64_t next_event() const;
  void run_next_event();
  void hand_cycle();
  void send_garbage();
  void begin_fault();
  void drain_monitor();

  ManualClock clock_;
  BusMode bus_mode_;
  CanBackendConfig config_;
  std::int64_t period_ns_;
  std::mt19937_64 rng_;
  bool flood_;
  double legit_share_;  // bus time of one cycle's own frames over the period
  VirtualBus bus_;
  std::unique_ptr<VirtualEndpoint> host_end_;
  std::unique_ptr<VirtualEndpoint> hand_end_;
  std::unique_ptr<VirtualEndpoint> garbage_end_;
  std::unique_ptr<VirtualEndpoint> monitor_;
  std::unique_ptr<Transport> host_transport_;
  std::unique_ptr<Transport> hand_transport_;
  graspctl::test::TestHand hand_;
  std::unique_ptr<HandEmulator> emulator_;
  std::unique_ptr<CanHandBackend> host_;

  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  std::int64_t next_cycle_ = 0;
  std::int64_t next_garbage_ = 0;
  std::int64_t next_fault_ = kNever;
  std::int64_t next_heartbeat_ = kNever;
  Fault fault_ = Fault::kSilence;
  bool in_fault_ = false;
  bool host_silent_ = false;
  std::vector<Frame> last_states_;  // the frames of the hand's last state, for kFrozen
  Frame last_status_;
  std::int64_t last_state_ = 0;
  std::int64_t last_state_before_fault_ = 0;
  std::int64_t fault_began_ = kNever;
  std::int64_t last_command_seen_ = 0;
  std::int64_t last_command_before_limp_ = 0;
  std::int64_t went_limp_ = kNever;
  std::vector<SentCommand> sent_;
  std::uint64_t garbage_sent_ = 0;
  std::uint64_t garbage_to_host_ = 0;
  double bus_time_ = 0.0;
  double load_at_fault_ = 0.0;

  friend class HandSide;
};

//! The host's filters on a real interface (open_can_backend): only what the hand sends.
std::vector<Filter> host_filters();

}  // namespace graspctl::can::test
