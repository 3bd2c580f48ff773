#include "controller/contact_detector.hpp"

#include <fmt/format.h>

#include <cmath>

#include "controller/errors.hpp"

namespace graspctl {

ContactDetector::ContactDetector(int finger_count, double threshold, int window, int debounce)
    : finger_count_(finger_count), threshold_(threshold), window_(window), debounce_(debounce) {
  if (finger_count < 1 || finger_count > kMaxFingers)
    throw ConfigError(fmt::format("contact detector: expected 1 to {} fingers, found {}",
                                  kMaxFingers, finger_count));
  if (!(threshold > 0.0) || !std::isfinite(threshold))
    throw ConfigError(fmt::format(
        "controller parameter contact_threshold: expected a positive torque in Nm, found {}",
        threshold));
  if (window < 1 || window > kMaxContactWindow)
    throw ConfigError(
        fmt::format("controller parameter contact_window: expected 1 to {} cycles, found {}",
                    kMaxContactWindow, window));
  if (debounce < 1)
    throw ConfigError(fmt::format(
        "controller parameter contact_debounce: expected at least 1 cycle, found {}", debounce));
  reset();
}

void ContactDetector::reset() noexcept {
  head_ = 0;
  samples_ = 0;
  for (FingerMatrix& m : ring_)
    m.setZero();
  sum_.setZero();
  raw_.setZero();
  filtered_.setZero();
  above_.fill(0);
  contact_.fill(false);
  contact_time_.fill(std::numeric_limits<double>::quiet_NaN());
  onset_time_.fill(std::numeric_limits<double>::quiet_NaN());
}

void ContactDetector::update(const FingerMatrix& measured, const FingerMatrix& commanded,
                             double time) noexcept {
  const FingerMatrix estimate = measured - commanded;
  if (!estimate.leftCols(finger_count_).allFinite()) return;
  raw_ = estimate;
  // moving average over the last window_ samples: a ring buffer and a running sum
  FingerMatrix& slot = ring_[static_cast<std::size_t>(head_)];
  sum_ += estimate - slot;
  slot = estimate;
  head_ = (head_ + 1) % window_;
  if (samples_ < window_) ++samples_;
  // the running sum drifts by rounding; rebuild it once per lap of the ring
  if (head_ == 0) {
    sum_.setZero();
    for (int i = 0; i < samples_; ++i)
      sum_ += ring_[static_cast<std::size_t>(i)];
  }
  filtered_ = sum_ / static_cast<double>(window_);

  for (int f = 0; f < finger_count_; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    if (contact_[fs]) continue;
    if (filtered_.col(f).cwiseAbs().maxCoeff() > threshold_) {
      if (above_[fs] == 0) onset_time_[fs] = time;
      if (++above_[fs] >= debounce_) {
        contact_[fs] = true;
        contact_time_[fs] = time;
      }
    } else {
      above_[fs] = 0;
      onset_time_[fs] = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

int ContactDetector::contact_count() const noexcept {
  int n = 0;
  for (int f = 0; f < finger_count_; ++f)
    n += contact_[static_cast<std::size_t>(f)] ? 1 : 0;
  return n;
}

}  // namespace graspctl
