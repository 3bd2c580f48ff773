#pragma once
//! A grasp trial on a hand without a simulated world around it: the real hand over CAN, or the
//! hand emulator standing in for it. Nothing measures where the object is, so an operator takes
//! part: the guide shows where to place the object and waits for the operator's go, the
//! controller closes the fingers (the very GraspController of the simulated trials), the hand
//! holds the grasp while the operator lifts and tests it, and the operator gives the outcome, a
//! reason and a note. The metrics are those the hand itself measures (which finger touched first
//! and when, each finger's contact time, the grasp forces from the joint torques); the ones that
//! need the object's pose stay NaN.

#include <atomic>
#include <string>

#include "controller/hand_backend.hpp"
#include "controller/hand_model.hpp"
#include "protocol/trial_plan.hpp"
#include "protocol/trial_types.hpp"

namespace graspctl {

//! What the operator said about a trial.
struct Verdict {
  Outcome outcome = Outcome::kFailure;
  std::string reason;  //!< a failure reason (TrialResult's words), empty on success
  std::string note;
  std::string operator_name;
  //! the operator's judgement of a manual bump or pull of the held grasp (a success only): 1 it
  //! held, 0 it did not, -1 not tried
  int manual_disturbance = -1;
};

//! Answer to a poll of the guide.
enum class GuideAnswer : std::uint8_t {
  kWait = 0,  //!< the operator has not answered yet: poll again next cycle
  kGo = 1,    //!< go on
  kStop = 2,  //!< stop the campaign here: the trial ends as "stopped" and is not stored
};

//! The operator's side of a real-hand trial. The trial calls it from its own thread; the poll
//! functions are called once per control cycle and must return at once (no blocking, no
//! allocation: read what another thread, a terminal or the console, has set).
class TrialGuide {
 public:
  virtual ~TrialGuide() = default;
  //! The trial begins, the fingers are opening: show the operator where to place the object
  //! (spec's object, form, approach and offset) and how to confirm.
  virtual void place(const TrialSpec& spec) = 0;
  //! Polled while the hand waits open: kGo once the object is placed and the operator confirms.
  virtual GuideAnswer placed() noexcept = 0;
  //! After every control cycle, for a live view (the cycle's scene is null on a real hand).
  virtual void on_cycle(const TrialCycle& /*cycle*/) noexcept {}
  //! The fingers have grasped (or the closing timed out) and hold: ask the operator to lift and
  //! test the grasp and to judge it; measured has the hand's own metrics.
  virtual void judge(const TrialResult& measured) = 0;
  //! Polled while the hand holds: kGo with out set once the operator has judged.
  virtual GuideAnswer verdict(Verdict& out) noexcept = 0;
};

//! How a real-hand trial runs.
struct HandTrialOptions {
  //! when it turns true the hand is stopped at once (the backend's emergency stop when it has
  //! one, zero torque otherwise) and the trial ends as an error with reason "emergency_stop"
  const std::atomic<bool>* emergency_stop = nullptr;
  double settle_time = 0.2;      //!< the fingers open before the guide asks for the object [s]
  double closing_timeout = 4.0;  //!< the fingers hold anyway after this long [s]
  double squeeze_wait = 0.4;     //!< grasped to the operator's test [s]
  double release_time = 0.5;     //!< after the verdict the fingers open for this long [s]
};

//! Runs one trial on backend with the operator's guide and returns the hand's metrics with the
//! operator's verdict (judged_by, note). A fault of the backend ends it as an error with the
//! fault's name as reason. Throws ConfigError for bad input only (as run_trial does).
TrialResult run_hand_trial(const TrialSpec& spec, HandBackend& backend, TrialGuide& guide,
                           const HandTrialOptions& options = {});

}  // namespace graspctl
