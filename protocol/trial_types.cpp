#include "protocol/trial_types.hpp"

#include <fmt/format.h>

#include <cmath>

namespace graspctl {

std::string contact_time_text(double time_from_closing, int decimals) {
  return fmt::format("{:.{}f} s {} the closing began", std::abs(time_from_closing), decimals,
                     time_from_closing < 0.0 ? "before" : "after");
}

const char* to_string(Engine engine) noexcept {
  return engine == Engine::kMujoco ? "mujoco" : "ode";
}

std::optional<Engine> parse_engine(std::string_view name) noexcept {
  if (name == "ode") return Engine::kOde;
  if (name == "mujoco") return Engine::kMujoco;
  return std::nullopt;
}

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
