#include "controller/hand_state.hpp"

#include <algorithm>
#include <cmath>

#include "controller/hand_backend.hpp"

namespace graspctl {

int clamp_to_limits(const HandModel& model, TorqueCommand& cmd) noexcept {
  int clamped = 0;
  const int n = std::min(cmd.finger_count, model.finger_count());
  for (int f = 0; f < n; ++f) {
    const FingerModel& finger = model.fingers()[static_cast<std::size_t>(f)];
    for (int j = 0; j < kDofPerFinger; ++j) {
      const double limit = finger.joints[static_cast<std::size_t>(j)].max_torque;
      double& t = cmd.tau(j, f);
      if (!std::isfinite(t)) {
        t = 0.0;  // a non-finite command is never passed on
        ++clamped;
      } else if (t > limit || t < -limit) {
        t = std::clamp(t, -limit, limit);
        ++clamped;
      }
    }
  }
  return clamped;
}

bool all_finite(const HandState& s) noexcept {
  const int n = std::clamp(s.finger_count, 0, kMaxFingers);
  return std::isfinite(s.time) && s.q.leftCols(n).allFinite() && s.dq.leftCols(n).allFinite() &&
         s.tau.leftCols(n).allFinite();
}

const char* to_string(FaultCode code) noexcept {
  switch (code) {
    case FaultCode::kNone:
      return "none";
    case FaultCode::kStaleState:
      return "stale_state";
    case FaultCode::kCommandLimit:
      return "command_limit";
    case FaultCode::kBusError:
      return "bus_error";
    case FaultCode::kEmergencyStop:
      return "emergency_stop";
    case FaultCode::kHandFault:
      return "hand_fault";
    case FaultCode::kNumerical:
      return "numerical";
  }
  return "unknown";
}

const char* to_string(BackendStatus status) noexcept {
  switch (status) {
    case BackendStatus::kOk:
      return "ok";
    case BackendStatus::kTimeout:
      return "timeout";
    case BackendStatus::kFault:
      return "fault";
    case BackendStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

}  // namespace graspctl
