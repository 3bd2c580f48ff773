#pragma once
//! The hardware interface that the controller and the trial runner talk to. The ODE simulation
//! (sim/) and the SocketCAN driver (drivers/) implement it; callers cannot tell them apart.

#include <array>
#include <cstdint>

#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! Result of a real-time backend call. Real-time calls return codes; they never throw.
enum class BackendStatus : std::uint8_t {
  kOk = 0,   //!< the call did what was asked
  kTimeout,  //!< no fresh data arrived in time (the watchdog's business)
  kFault,    //!< the backend is in a fault state; fault() says which
  kStopped,  //!< the backend was stopped (emergency stop or shutdown)
};

//! Kinds of fault a backend reports.
enum class FaultCode : std::uint8_t {
  kNone = 0,
  kStaleState,     //!< the hand's state did not arrive within the watchdog deadline
  kCommandLimit,   //!< a command was beyond the joint torque limits and was clamped
  kBusError,       //!< the bus reported an error (error passive, bus-off)
  kEmergencyStop,  //!< an emergency stop was requested
  kHandFault,      //!< the hand reported a fault of its own
  kNumerical,      //!< the simulation blew up (NaN or an exploding body)
};

//! A fault as reported by a backend: fixed-size so that reporting never allocates.
struct FaultReport {
  FaultCode code = FaultCode::kNone;
  double time = 0.0;                //!< when it happened [s]
  std::array<char, 128> message{};  //!< a short human-readable description, NUL-terminated
};

//! Name of a fault code, for logs and tables.
const char* to_string(FaultCode code) noexcept;
//! Name of a backend status, for logs and tables.
const char* to_string(BackendStatus status) noexcept;

//! The cyclic interface to a hand. A cycle is read(), compute, write(), wait_next_cycle().
class HandBackend {
 public:
  virtual ~HandBackend() = default;
  HandBackend() = default;
  HandBackend(const HandBackend&) = delete;
  HandBackend& operator=(const HandBackend&) = delete;

  //! The hand this backend drives.
  virtual const HandModel& model() const noexcept = 0;
  //! Nominal cycle period [s].
  virtual double cycle_period() const noexcept = 0;
  //! Copies the latest measured state into out.
  virtual BackendStatus read(HandState& out) noexcept = 0;
  //! Sends a torque command; torques beyond the joint limits are clamped.
  virtual BackendStatus write(const TorqueCommand& command) noexcept = 0;
  //! Blocks (or, in simulation, advances time) until the next cycle begins.
  virtual BackendStatus wait_next_cycle() noexcept = 0;
  //! The first fault since the start or the last recovery (the cause of any later ones), or kNone.
  virtual FaultReport fault() const noexcept = 0;
};

}  // namespace graspctl
