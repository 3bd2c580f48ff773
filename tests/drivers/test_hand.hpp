#pragma once
// A small hand for the driver tests: every actuated joint is a damped unit inertia driven by its
// commanded torque, integrated once per cycle; its torque sensor reads the applied torque. It
// records what it was commanded, so that tests can see what reached the motors.

#include <cstdint>
#include <limits>

#include "controller/hand_backend.hpp"

namespace graspctl::test {

class TestHand final : public HandBackend {
 public:
  explicit TestHand(const HandModel& model, double period = 0.001)
      : model_(model), period_(period) {
    state_.finger_count = model.finger_count();
  }
  const HandModel& model() const noexcept override { return model_; }
  double cycle_period() const noexcept override { return period_; }
  BackendStatus read(HandState& out) noexcept override {
    out = state_;
    return blown_up_ ? BackendStatus::kFault : BackendStatus::kOk;
  }
  BackendStatus write(const TorqueCommand& command) noexcept override {
    last_ = command;
    ++writes_;
    return BackendStatus::kOk;
  }
  BackendStatus wait_next_cycle() noexcept override {
    const int n = state_.finger_count;
    const FingerMatrix tau = last_.enabled ? last_.tau : FingerMatrix::Zero();
    // semi-implicit Euler of q'' = tau - 2 q'
    state_.dq.leftCols(n) += period_ * (tau.leftCols(n) - 2.0 * state_.dq.leftCols(n));
    state_.q.leftCols(n) += period_ * state_.dq.leftCols(n);
    state_.tau.leftCols(n) = tau.leftCols(n);
    state_.time += period_;
    ++state_.sequence;
    if (blow_up_at_ > 0 && state_.sequence >= blow_up_at_) {
      blown_up_ = true;
      state_.q(0, 0) = std::numeric_limits<double>::quiet_NaN();
      fault_.code = FaultCode::kNumerical;
      fault_.message = {'b', 'l', 'o', 'w', 'n', ' ', 'u', 'p', 0};
      return BackendStatus::kFault;
    }
    return BackendStatus::kOk;
  }
  FaultReport fault() const noexcept override { return fault_; }

  const TorqueCommand& last_command() const { return last_; }
  int writes() const { return writes_; }
  HandState& state() { return state_; }
  void blow_up_at(std::uint32_t sequence) { blow_up_at_ = sequence; }

 private:
  const HandModel& model_;
  double period_;
  HandState state_;
  TorqueCommand last_;
  FaultReport fault_;
  int writes_ = 0;
  std::uint32_t blow_up_at_ = 0;
  bool blown_up_ = false;
};

}  // namespace graspctl::test
