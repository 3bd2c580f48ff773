#pragma once
//! The recorders of the metrics a hand's fingers give, on any backend: when each finger first
//! touched the object, and the grasp forces averaged over a window.

#include <array>
#include <cstddef>

#include "controller/grasp_plan.hpp"
#include "protocol/trial_types.hpp"

namespace graspctl {

//! When each finger first touched the object, and which touched first.
class ContactTimes {
 public:
  //! finger touches at time (the trial's clock); only its first touch counts
  void touched(int finger, double time) noexcept;
  //! writes the first finger, and when origin_known the times from origin (the start of the
  //! closing) into m
  void write(TrialMetrics& m, double origin, bool origin_known) const noexcept;

 private:
  std::array<double, kMaxFingers> at_{kNotSeen, kNotSeen, kNotSeen, kNotSeen, kNotSeen};
  int first_ = -1;
};

//! Each finger's grasp force, averaged over the cycles of a window [N].
class ForceAverage {
 public:
  //! one cycle's sample: force(finger) for each finger of the plan's form
  template <typename Force>
  void add(const GraspPlan& plan, Force&& force) {
    for (int k = 0; k < plan.form_size; ++k) {
      const int f = plan.form[static_cast<std::size_t>(k)];
      sum_[static_cast<std::size_t>(f)] += force(f);
    }
    ++samples_;
  }
  bool empty() const noexcept { return samples_ == 0; }
  double mean(int finger) const noexcept {
    return sum_[static_cast<std::size_t>(finger)] / samples_;
  }

 private:
  std::array<double, kMaxFingers> sum_{};
  int samples_ = 0;
};

}  // namespace graspctl
