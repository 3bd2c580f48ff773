#include "protocol/trial_script.hpp"

#include <cmath>

namespace graspctl {

std::string fault_reason(const HandBackend& backend, BackendStatus status) {
  const FaultCode code = backend.fault().code;
  if (code == FaultCode::kNumerical) return "blow_up";
  if (code == FaultCode::kNone) return to_string(status);
  return to_string(code);
}

bool ControlCycle::failed(BackendStatus status) {
  fault_ = fault_reason(backend_, status);
  return false;
}

TrialTiming ControlCycle::timing(Clock::time_point wall_start) const {
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  TrialTiming t;
  t.physics = seconds(backend_time_);
  t.controller = seconds(controller_time_);
  t.total = seconds(Clock::now() - wall_start);
  return t;
}

void ContactTimes::touched(int finger, double time) noexcept {
  const auto fi = static_cast<std::size_t>(finger);
  if (!std::isnan(at_[fi])) return;
  at_[fi] = time;
  if (first_ < 0 || time < at_[static_cast<std::size_t>(first_)]) first_ = finger;
}

bool ContactTimes::seen(int finger) const noexcept {
  return !std::isnan(at_[static_cast<std::size_t>(finger)]);
}

void ContactTimes::write(TrialMetrics& m, double origin, bool origin_known) const noexcept {
  m.first_contact_finger = first_;
  if (!origin_known) return;
  for (std::size_t f = 0; f < at_.size(); ++f)
    m.contact_time[f] = at_[f] - origin;
  if (first_ >= 0) m.first_contact_time = m.contact_time[static_cast<std::size_t>(first_)];
}

}  // namespace graspctl
