#include "sim/sim_backend.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "controller/errors.hpp"

namespace graspctl::sim {

int physics_steps_per_cycle(double cycle, double step) {
  const double ratio = cycle / step;
  const long steps = std::isfinite(ratio) ? std::lround(ratio) : 0;
  if (!(cycle > 0.0) || !(step > 0.0) || steps < 1 ||
      std::abs(ratio - static_cast<double>(steps)) > 1e-6)
    throw ConfigError(fmt::format(
        "the control cycle {:g} s (controller.cycle_period) is not a whole multiple of the "
        "physics step {:g} s (physics.step)",
        cycle, step));
  return static_cast<int>(steps);
}

SimBackend::SimBackend(Scene& scene, double cycle, const SensorParams& sensors)
    : scene_(scene),
      cycle_(cycle),
      steps_(physics_steps_per_cycle(cycle, scene.physics().step)),
      sensors_(sensors),
      rng_(sensors.seed) {
  if (!(sensors.torque_noise >= 0.0))
    throw ConfigError("simulation: the torque sensor noise must not be negative");
  state_.finger_count = scene.hand().finger_count();
  measure();
}

void SimBackend::set_fault(FaultCode code, const char* message) noexcept {
  fault_.code = code;
  fault_.time = scene_.time();
  std::snprintf(fault_.message.data(), fault_.message.size(), "%s", message);
}

BackendStatus SimBackend::read(HandState& out) noexcept {
  if (stopped_) return BackendStatus::kStopped;
  if (scene_.blown_up()) return BackendStatus::kFault;
  out = state_;
  return BackendStatus::kOk;
}

BackendStatus SimBackend::write(const TorqueCommand& command) noexcept {
  if (stopped_) return BackendStatus::kStopped;
  if (scene_.blown_up()) return BackendStatus::kFault;
  TorqueCommand clamped = command;
  clamped.finger_count = scene_.hand().finger_count();
  if (clamp_to_limits(scene_.hand(), clamped) > 0) ++clamped_;
  enabled_ = command.enabled;
  applied_.setZero();
  const int n = std::min(command.finger_count, scene_.hand().finger_count());
  if (enabled_) applied_.leftCols(n) = clamped.tau.leftCols(n);
  return BackendStatus::kOk;
}

BackendStatus SimBackend::wait_next_cycle() noexcept {
  if (stopped_) return BackendStatus::kStopped;
  if (scene_.blown_up()) return BackendStatus::kFault;
  // an engine may keep per-thread data, and a linked hand steps the world on its emulator's
  // thread
  if (!scene_.ready_this_thread()) {
    set_fault(FaultCode::kNumerical, "the simulation could not set up its engine on this thread");
    return BackendStatus::kFault;
  }
  contact_sum_.setZero();
  const int messages_before = scene_.solver_messages();
  const auto count_messages = [&] {
    solver_messages_.fetch_add(scene_.solver_messages() - messages_before,
                               std::memory_order_relaxed);
  };
  for (int i = 0; i < steps_; ++i) {
    if (scene_.step(applied_) != PhysicsStatus::kOk) {
      count_messages();
      set_fault(FaultCode::kNumerical,
                "the simulation blew up (NaN, a runaway body or a torn joint)");
      return BackendStatus::kFault;
    }
    contact_sum_ += scene_.contact_torque();
  }
  count_messages();
  ++sequence_;
  measure();
  return BackendStatus::kOk;
}

void SimBackend::measure() noexcept {
  state_.time = scene_.time();
  state_.sequence = sequence_;
  scene_.joint_state(state_.q, state_.dq);
  // eq. (14)'s tau: what the joint torque sensor reads, actuator plus contact load plus noise
  const int n = scene_.hand().finger_count();
  for (int f = 0; f < n; ++f) {
    for (int j = 0; j < kDofPerFinger; ++j) {
      const double contact = scene_.mounted(f) ? contact_sum_(j, f) / steps_ : 0.0;
      state_.tau(j, f) = applied_(j, f) + contact + sensors_.torque_noise * noise_(rng_);
    }
  }
}

}  // namespace graspctl::sim
