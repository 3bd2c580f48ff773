#pragma once
//! The parts of a trial's script that every backend runs alike, the simulated hand and the real
//! one: the control cycle around the GraspController (measure, control, command, wait), the
//! script's stage clock, and the recorders of the metrics the hand's fingers give (when each
//! finger first touched, the grasp forces averaged over a window). The backends differ in what
//! they are: the simulation moves an arm and judges from the physics, a real hand waits for its
//! operator.

#include <array>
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

//! One control cycle after another: read the hand's state, run the controller's step, write its
//! command, wait for the next cycle; the controller's and the backend's time are summed apart.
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
  bool run() {
    return run([](const HandState&) {}, [] {});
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

//! Where the script is and since when: a stage is entered at a time of the trial's clock.
template <typename Stage>
class StageClock {
 public:
  explicit StageClock(Stage first) noexcept : stage_(first) {}
  void enter(Stage stage, double now) noexcept {
    stage_ = stage;
    start_ = now;
  }
  Stage stage() const noexcept { return stage_; }
  double start() const noexcept { return start_; }
  //! how long the stage has lasted at now, with a nanosecond's slack so that a stage of a whole
  //! number of cycles ends on its last cycle [s]
  double elapsed(double now) const noexcept { return now - start_ + 1e-9; }

 private:
  Stage stage_;
  double start_ = 0.0;
};

//! When each finger first touched the object, and which touched first.
class ContactTimes {
 public:
  //! finger touches at time (the trial's clock); only its first touch counts
  void touched(int finger, double time) noexcept;
  bool seen(int finger) const noexcept;
  int first_finger() const noexcept { return first_; }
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
