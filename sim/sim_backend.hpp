#pragma once
//! The simulated hand behind the HandBackend interface: each cycle it applies the last torque
//! command, advances the scene by one control period (several physics steps) and measures what a
//! real hand's sensors report. The controller cannot tell it from the SocketCAN hand.
//!
//! Joint torque sensors are emulated (ODE's joint feedback does not include applied torques):
//! tau = commanded actuator torque (after clamping) + the torque that the contact forces exert on
//! the joint (averaged over the cycle's physics steps) + Gaussian noise (seeded). The external
//! torque the contact detector looks for is therefore tau - tau_commanded.

#include <atomic>
#include <cstdint>
#include <random>

#include "controller/contact_detector.hpp"
#include "controller/hand_backend.hpp"
#include "sim/scene.hpp"

namespace graspctl::sim {

//! The physics steps of one control cycle: cycle / step, a whole number of at least 1. Throws
//! ConfigError naming both when cycle is not a whole multiple of step.
int physics_steps_per_cycle(double cycle, double step);

//! Sensor emulation settings.
struct SensorParams {
  double torque_noise = kTorqueSensorNoise;  //!< standard deviation of the sensor noise [Nm]
  std::uint64_t seed = 1;                    //!< seeds the noise
};

//! A HandBackend over a Scene that the caller owns (and may script between cycles: the palm's
//! path, the object). Real-time calls never allocate and never throw.
class SimBackend final : public HandBackend {
 public:
  //! cycle: control period [s], a whole multiple of the scene's physics step.
  SimBackend(Scene& scene, double cycle = 0.001, const SensorParams& sensors = {});

  const HandModel& model() const noexcept override { return scene_.hand(); }
  double cycle_period() const noexcept override { return cycle_; }
  BackendStatus read(HandState& out) noexcept override;
  BackendStatus write(const TorqueCommand& command) noexcept override;
  BackendStatus wait_next_cycle() noexcept override;
  FaultReport fault() const noexcept override { return fault_; }

  Scene& scene() noexcept { return scene_; }
  //! Physics steps per control cycle.
  int steps_per_cycle() const noexcept { return steps_; }
  //! The torques applied in the current cycle, after clamping [Nm].
  const FingerMatrix& applied_torque() const noexcept { return applied_; }
  //! Commands clamped to the joint torque limits so far.
  int clamped_commands() const noexcept { return clamped_; }
  //! Stops the backend: later calls return kStopped.
  void stop() noexcept { stopped_ = true; }
  //! The engine's messages (LCP warnings) raised by this backend's physics steps so far [-], on
  //! whichever thread steps (a hand emulator's, through a CAN link); readable from any thread.
  int solver_messages() const noexcept { return solver_messages_.load(std::memory_order_relaxed); }

 private:
  void measure() noexcept;
  void set_fault(FaultCode code, const char* message) noexcept;

  Scene& scene_;
  double cycle_;
  int steps_;
  SensorParams sensors_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  FingerMatrix applied_ = FingerMatrix::Zero();
  FingerMatrix contact_sum_ = FingerMatrix::Zero();
  HandState state_;
  FaultReport fault_;
  std::uint32_t sequence_ = 0;
  int clamped_ = 0;
  std::atomic<int> solver_messages_{0};
  bool enabled_ = true;
  bool stopped_ = false;
};

}  // namespace graspctl::sim
