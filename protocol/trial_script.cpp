#include "protocol/trial_script.hpp"

#include <string>

namespace graspctl {

bool TrialScript::run(ScriptedTrial& trial) {
  while (trial.cycle()) {
    trial.after_cycle();
    if (advance(trial)) return false;
    if (trial.decided()) return true;
  }
  return false;
}

void TrialScript::enter(ScriptedTrial& trial, TrialStage stage) {
  stage_ = stage;
  start_ = trial.time();
  if (stage == TrialStage::kClose) controller_.start_closing(cycle_.state().time + dt_);
  trial.entered(stage);
}

bool TrialScript::advance(ScriptedTrial& trial) {
  const double in_stage = elapsed(trial.time());
  switch (stage_) {
    case TrialStage::kSettle:
      if (in_stage >= times_.settle) enter(trial, TrialStage::kApproach);
      break;
    case TrialStage::kApproach: {
      bool stop = false;
      if (trial.approached(in_stage, stop)) enter(trial, TrialStage::kClose);
      return stop;
    }
    case TrialStage::kClose:
      if (controller_.phase() == GraspPhase::kGrasped)
        enter(trial, TrialStage::kSqueeze);
      else if (trial.closing_at_rest(in_stage) || in_stage >= times_.closing_timeout)
        enter(trial, TrialStage::kLift);
      break;
    case TrialStage::kSqueeze:
      if (in_stage >= times_.squeeze) enter(trial, TrialStage::kLift);
      break;
    case TrialStage::kLift:
      if (trial.lifted(in_stage)) enter(trial, TrialStage::kHold);
      break;
    case TrialStage::kHold:
      return in_stage >= times_.hold;
  }
  return false;
}

void classify_outcome(TrialResult& result, std::string_view error, Outcome judged,
                      std::string_view reason) {
  if (!error.empty()) {
    result.outcome = Outcome::kError;
    result.failure_reason = std::string(error);
    return;
  }
  result.outcome = judged;
  result.failure_reason = judged == Outcome::kSuccess ? "" : std::string(reason);
}

}  // namespace graspctl
