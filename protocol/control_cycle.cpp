#include "protocol/control_cycle.hpp"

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

}  // namespace graspctl
