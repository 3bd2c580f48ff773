#pragma once
//! The script every trial runs, on the simulated hand and on the real one: settle, approach,
//! close, squeeze, lift, hold (TrialStage), one stage after another around the control cycles.
//! The script decides when the closing starts and ends and when the squeeze ends; what moves the
//! object within reach, tests the grasp and judges it is the backend's (ScriptedTrial): the
//! simulation moves an arm and judges from the physics, a real hand waits for its operator.

#include <string_view>

#include "controller/grasp_controller.hpp"
#include "protocol/control_cycle.hpp"
#include "protocol/trial_types.hpp"

namespace graspctl {

//! What a backend's trial does at the script's points. On a real hand the stages read: the
//! approach is the operator placing the object, the lift the operator's test and verdict, the
//! hold the fingers' release.
class ScriptedTrial {
 public:
  virtual ~ScriptedTrial() = default;
  //! one control cycle; false ends the trial (a fault, a stop)
  virtual bool cycle() = 0;
  //! the trial's clock after the last cycle [s]
  virtual double time() const noexcept = 0;
  //! after each cycle, before the script's transitions: the metrics, a trace, the observers
  virtual void after_cycle() = 0;
  //! the script has just entered stage (the closing has already been started)
  virtual void entered(TrialStage stage) = 0;
  //! in the approach: whether the object is within the open hand now; false with stop set ends
  //! the trial
  virtual bool approached(double in_stage, bool& stop) = 0;
  //! in a closing that has not grasped: whether it ends before the timeout (the fingers at rest)
  virtual bool closing_at_rest(double /*in_stage*/) { return false; }
  //! in the lift: whether the grasp has been tested
  virtual bool lifted(double in_stage) = 0;
  //! after the transitions: whether the outcome is decided, so that the trial may end early
  virtual bool decided() { return false; }
};

//! How long the stages the script itself times last [s].
struct ScriptTimes {
  double settle = 0.2;
  double closing_timeout = 4.0;  //!< a closing that has not grasped goes on to the lift
  double squeeze = 0.4;          //!< grasped to the lift
  double hold = 1.0;             //!< on a real hand: the fingers' release
};

//! The stages of one trial, the controller's closing started at the approach's end.
class TrialScript {
 public:
  //! cycle_period: of the control cycle [s]; the closing starts with the next cycle
  TrialScript(const ControlCycle& cycle, GraspController& controller, const ScriptTimes& times,
              double cycle_period) noexcept
      : cycle_(cycle), controller_(controller), times_(times), dt_(cycle_period) {}

  //! Runs trial's cycles to the end of the hold or until trial ends them. True when it ended
  //! early because the outcome was decided.
  bool run(ScriptedTrial& trial);

  TrialStage stage() const noexcept { return stage_; }
  //! when the stage was entered, on the trial's clock [s]
  double start() const noexcept { return start_; }
  //! how long the stage has lasted at now, with a nanosecond's slack so that a stage of a whole
  //! number of cycles ends on its last cycle [s]
  double elapsed(double now) const noexcept { return now - start_ + 1e-9; }

 private:
  void enter(ScriptedTrial& trial, TrialStage stage);
  //! the transitions after a cycle; true once the script has ended
  bool advance(ScriptedTrial& trial);

  const ControlCycle& cycle_;
  GraspController& controller_;
  ScriptTimes times_;
  double dt_;
  TrialStage stage_ = TrialStage::kSettle;
  double start_ = 0.0;
};

//! The one place a trial's outcome is set: an error when it ended early (error: a stop, a
//! fault), else the judged outcome, with the failure reason on anything but a success.
void classify_outcome(TrialResult& result, std::string_view error, Outcome judged,
                      std::string_view reason);

}  // namespace graspctl
