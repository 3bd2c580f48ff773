#pragma once
//! Contact detection from the joint torque sensors.
//!
//! Sensor model (agreed with the simulation and the drivers): the torque sensor of joint j reads
//!     tau_meas(j) = tau_cmd(j) + tau_ext(j) + noise,
//! with tau_cmd the (clamped) torque commanded in the previous cycle, tau_ext = J_c^T F_c the
//! torque of the external contact forces, and Gaussian noise (sigma kTorqueSensorNoise: the
//! paper's "less than 0.01 Nm" read as two sigma). A positive tau_ext turns the joint in its
//! positive direction. The detector averages tau_meas - tau_cmd over `window` cycles and declares
//! contact on a finger when any of its joints' average exceeds `threshold` for `debounce`
//! consecutive cycles; a declared contact is latched until reset. The false-contact rate and the
//! latency are measured in docs/controller.md, "Contact detection and the sensor model".

#include <Eigen/Core>
#include <array>
#include <limits>

#include "controller/hand_model.hpp"

namespace graspctl {
//! Standard deviation of the joint torque sensor noise that the simulation emulates and the
//! detector's defaults are set for [Nm] (see above).
inline constexpr double kTorqueSensorNoise = 0.005;
}  // namespace graspctl
#include "controller/hand_state.hpp"

namespace graspctl {

//! Longest moving-average window the detector accepts [cycles].
inline constexpr int kMaxContactWindow = 64;

//! Per-finger contact detection on the estimated external joint torques.
class ContactDetector {
 public:
  //! threshold [Nm] > 0, 1 <= window <= kMaxContactWindow, debounce >= 1; throws ConfigError
  //! naming the parameter otherwise.
  ContactDetector(int finger_count, double threshold, int window, int debounce);

  //! One cycle: measured sensor torques and the torques commanded in the previous cycle
  //! (3 x kMaxFingers) [Nm], at time [s]. Non-finite readings are ignored for that cycle.
  void update(const FingerMatrix& measured, const FingerMatrix& commanded, double time) noexcept;
  //! Forgets every contact and every filter sample.
  void reset() noexcept;

  //! Whether finger f has been declared in contact.
  bool in_contact(int f) const noexcept { return contact_[static_cast<std::size_t>(f)]; }
  //! When finger f's contact was declared [s], NaN if it has not been.
  double contact_time(int f) const noexcept { return contact_time_[static_cast<std::size_t>(f)]; }
  //! When the run of above-threshold samples that led to the declaration began [s] (NaN if none).
  double onset_time(int f) const noexcept { return onset_time_[static_cast<std::size_t>(f)]; }
  //! Raw estimate tau_meas - tau_cmd of the latest cycle [Nm] (3 x kMaxFingers).
  const FingerMatrix& external_torque() const noexcept { return raw_; }
  //! Moving average of the estimate [Nm] (3 x kMaxFingers).
  const FingerMatrix& filtered_torque() const noexcept { return filtered_; }
  //! Number of fingers in contact.
  int contact_count() const noexcept;
  //! Cycles within which a step of external torque of at least 1.5 * threshold on one joint is
  //! declared, counting the cycle of the step as the first, with sensor noise of sigma up to
  //! threshold / 2 (see above for how the bound was measured).
  int latency_bound_cycles() const noexcept { return window_ + debounce_ + 10; }

  double threshold() const noexcept { return threshold_; }
  int window() const noexcept { return window_; }
  int debounce() const noexcept { return debounce_; }

 private:
  int finger_count_;
  double threshold_;
  int window_;
  int debounce_;
  int head_ = 0;     // next slot of the ring buffer
  int samples_ = 0;  // samples in the ring buffer (up to window_)
  std::array<FingerMatrix, kMaxContactWindow> ring_{};
  FingerMatrix sum_ = FingerMatrix::Zero();
  FingerMatrix raw_ = FingerMatrix::Zero();
  FingerMatrix filtered_ = FingerMatrix::Zero();
  std::array<int, kMaxFingers> above_{};
  std::array<bool, kMaxFingers> contact_{};
  std::array<double, kMaxFingers> contact_time_{};
  std::array<double, kMaxFingers> onset_time_{};
};

}  // namespace graspctl
