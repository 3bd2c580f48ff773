#include "protocol/trial_types.hpp"

namespace graspctl {

const char* to_string(Outcome outcome) noexcept {
  switch (outcome) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kFailure:
      return "failure";
    case Outcome::kError:
      return "error";
  }
  return "unknown";
}

const char* to_string(TrialStage stage) noexcept {
  switch (stage) {
    case TrialStage::kSettle:
      return "settle";
    case TrialStage::kApproach:
      return "approach";
    case TrialStage::kClose:
      return "close";
    case TrialStage::kSqueeze:
      return "squeeze";
    case TrialStage::kLift:
      return "lift";
    case TrialStage::kHold:
      return "hold";
  }
  return "unknown";
}

}  // namespace graspctl
