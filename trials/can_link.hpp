#pragma once
//! The CAN path of a whole trial: a HandLink (protocol/trial_types.hpp) that puts the hand's CAN
//! protocol between the grasp controller and the simulated hand. The simulated hand is served by a
//! HandEmulator in its own thread, in lockstep (one hand cycle per fresh command), and the
//! controller talks to a started CanHandBackend, over an in-process virtual bus or a SocketCAN
//! interface. In lockstep the world steps only between the controller's write() and the arrival
//! of the next state, so a trial through the link replays exactly whatever the machine's speed.
//!
//! What the controller sees through the link differs from the in-process run only by the
//! protocol's fixed-point fields (docs/can-protocol.md, "Scaling"): positions to 0.1 mrad,
//! velocities to 1 mrad/s, torques to 0.1 mNm, and the time of a state is its cycle counter times
//! the period. wire_link() applies exactly that in process, without a bus or a thread.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "controller/hand_backend.hpp"
#include "drivers/can_hand_backend.hpp"
#include "drivers/can_protocol.hpp"
#include "drivers/clock.hpp"
#include "drivers/hand_emulator.hpp"
#include "drivers/transport.hpp"
#include "drivers/virtual_bus.hpp"
#include "protocol/trial_types.hpp"

namespace graspctl {

//! Where the link's traffic goes and how long each side waits for the other.
struct CanLinkConfig {
  can::BusMode bus = can::BusMode::kFd;
  //! The hand's cycle rate [Hz]. 0: the simulated hand's own rate (1 / its cycle period); any
  //! other value must equal it, since one hand cycle is one simulated cycle.
  double rate_hz = 0.0;
  //! Empty: an in-process virtual bus (two endpoints). Otherwise a SocketCAN interface ("vcan0",
  //! "can0") on which the emulator and the driver each open a socket; the protocol has no node
  //! addresses, so one link at a time per interface (trials side by side need virtual buses).
  std::string iface;
  //! The host's watchdog: longest wait for a fresh state [s]. In lockstep a hand cycle is one
  //! simulated cycle computed by the emulator's thread, which on a loaded machine (two busy cores
  //! in CI, or an emulated machine without KVM) may wait tens of milliseconds for a core: the
  //! deadline covers the slowest cycle such a machine gives, not the real hand's 5 ms.
  double state_timeout = 2.0;
  //! The emulator's watchdog: longest gap between fresh commands [s]. The gap includes all the
  //! trial does between two cycles (the controller, the trace, a live view's observer), so it is
  //! generous too; a host that dies still leaves the hand limp within it.
  double command_timeout = 5.0;
  //! Longest wait for the emulator to answer the driver's start() [s].
  double connect_timeout = 5.0;
  //! Receives the emulator's log lines (mode changes, its watchdog); empty: discarded.
  std::function<void(const char* line)> log;
};

//! A HandBackend that owns the whole CAN path to a simulated hand: the bus (or the sockets), the
//! emulator and its thread, and the started driver. The controller's calls go to the driver.
class CanLink final : public HandBackend {
 public:
  //! Starts the emulator serving simulated (which must outlive the link) and starts the driver.
  //! Throws ConfigError for a rate that is not the simulated hand's, CanError when the interface
  //! cannot be opened, the bus mode cannot carry the rate, or the emulator does not answer.
  CanLink(HandBackend& simulated, const CanLinkConfig& config);
  //! Stops and joins the emulator (its motors limp), then stops the driver.
  ~CanLink() override;

  const HandModel& model() const noexcept override { return driver_->model(); }
  double cycle_period() const noexcept override { return driver_->cycle_period(); }
  BackendStatus read(HandState& out) noexcept override { return driver_->read(out); }
  BackendStatus write(const TorqueCommand& command) noexcept override {
    return driver_->write(command);
  }
  BackendStatus wait_next_cycle() noexcept override { return driver_->wait_next_cycle(); }
  //! The driver's fault, except that a hand fault which the emulator's simulated hand raised by
  //! blowing up is kNumerical (the protocol carries it as a sensor fault; the link knows better).
  FaultReport fault() const noexcept override;

  //! Stops the emulator and waits for its thread: the hand's motors go limp and it falls silent,
  //! as a hand that loses power. The driver's watchdog then sees stale state. Idempotent.
  void stop_emulator() noexcept;
  //! True until stop_emulator() (or the destructor) ran.
  bool emulator_running() const noexcept { return thread_.joinable(); }

  can::CanHandBackend& driver() noexcept { return *driver_; }
  const can::CanHandBackend& driver() const noexcept { return *driver_; }
  //! The emulator; read its counters and mode only after stop_emulator() (its thread owns it).
  const can::HandEmulator& emulator() const noexcept { return *emulator_; }
  //! The in-process bus (to inject frames from another node), or null on a SocketCAN interface.
  can::VirtualBus* virtual_bus() noexcept { return bus_.get(); }
  const CanLinkConfig& config() const noexcept { return config_; }

 private:
  CanLinkConfig config_;
  can::SteadyClock clock_;
  std::unique_ptr<can::VirtualBus> bus_;
  std::unique_ptr<can::Transport> hand_side_;
  std::unique_ptr<can::HandEmulator> emulator_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::unique_ptr<can::CanHandBackend> driver_;
};

//! The HandLink of TrialOptions::hand_link that runs a trial through a CanLink.
HandLink can_link(CanLinkConfig config);

//! The CAN path without a bus or a thread: the simulated hand's states and the controller's
//! commands pass through the protocol's encoders and decoders in process, exactly as a lockstep
//! CanLink carries them (both ends clamp to the torque limits, the time of a state is its counter
//! times the period). A trial through it gives the very TrialResult that the same trial through
//! a CanLink gives, which is how the tests tell the link's transport from its quantisation.
//! A fault of the simulated hand is reported as a CanLink reports it: kNumerical for a blow-up,
//! kHandFault for any other.
HandLink wire_link(can::BusMode bus = can::BusMode::kFd);

}  // namespace graspctl
