#pragma once
//! The control cycle every trial runs, the simulated hand's and the real one's: read the hand's
//! state, run the GraspController's step, write its command, wait for the next cycle.

#include <chrono>
#include <string>
#include <utility>

#include "controller/grasp_controller.hpp"
#include "controller/hand_backend.hpp"
#include "protocol/trial_types.hpp"

namespace graspctl {

//! Why a backend call failed, as a trial's failure reason: "blow_up" for a simulation that blew
//! up, else the name of the backend's fault, else the name of the call's status.
std::string fault_reason(const HandBackend& backend, BackendStatus status);

//! One control cycle after another; the controller's and the backend's time are summed apart.
class ControlCycle {
 public:
  using Clock = std::chrono::steady_clock;

  ControlCycle(HandBackend& backend, GraspController& controller) noexcept
      : backend_(backend), controller_(controller) {}

  //! One cycle. before_step(state) runs once the state is read (the simulation sets gravity in
  //! the palm's frame there), before_write() between the controller's step and the command (the
  //! simulation sets the arm's target: a linked hand may step as soon as it has the command).
  //! False, with fault() set, when the backend fails.
  template <typename BeforeStep, typename BeforeWrite>
  bool run(BeforeStep&& before_step, BeforeWrite&& before_write) {
    const BackendStatus got = backend_.read(state_);
    if (got != BackendStatus::kOk) return failed(got);
    std::forward<BeforeStep>(before_step)(state_);
    const Clock::time_point c0 = Clock::now();
    controller_.step(state_, command_);
    controller_time_ += Clock::now() - c0;
    std::forward<BeforeWrite>(before_write)();
    const Clock::time_point h0 = Clock::now();
    BackendStatus st = backend_.write(command_);
    if (st == BackendStatus::kOk) st = backend_.wait_next_cycle();
    backend_time_ += Clock::now() - h0;
    return st == BackendStatus::kOk || failed(st);
  }

  const HandState& state() const noexcept { return state_; }
  //! why the last cycle failed (fault_reason), empty while none has
  const std::string& fault() const noexcept { return fault_; }
  //! the timing of the cycles so far, and the whole trial's since wall_start
  TrialTiming timing(Clock::time_point wall_start) const;

 private:
  bool failed(BackendStatus status);

  HandBackend& backend_;
  GraspController& controller_;
  HandState state_;
  TorqueCommand command_;
  std::string fault_;
  Clock::duration controller_time_{};
  Clock::duration backend_time_{};
};

}  // namespace graspctl
