#include "protocol/metric_recorders.hpp"

#include <cmath>

namespace graspctl {

void ContactTimes::touched(int finger, double time) noexcept {
  const auto fi = static_cast<std::size_t>(finger);
  if (!std::isnan(at_[fi])) return;
  at_[fi] = time;
  if (first_ < 0 || time < at_[static_cast<std::size_t>(first_)]) first_ = finger;
}

void ContactTimes::write(TrialMetrics& m, double origin, bool origin_known) const noexcept {
  m.first_contact_finger = first_;
  if (!origin_known) return;
  for (std::size_t f = 0; f < at_.size(); ++f)
    m.contact_time[f] = at_[f] - origin;
  if (first_ >= 0) m.first_contact_time = m.contact_time[static_cast<std::size_t>(first_)];
}

}  // namespace graspctl
