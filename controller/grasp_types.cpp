#include "controller/grasp_types.hpp"

namespace graspctl {

const char* to_string(Approach approach) noexcept {
  return approach == Approach::kTop ? "top" : "side";
}

const char* to_string(Strategy strategy) noexcept {
  return strategy == Strategy::kAdaptive ? "adaptive" : "non_adaptive";
}

std::optional<Approach> parse_approach(std::string_view text) noexcept {
  if (text == "top") return Approach::kTop;
  if (text == "side") return Approach::kSide;
  return std::nullopt;
}

std::optional<Strategy> parse_strategy(std::string_view text) noexcept {
  if (text == "adaptive") return Strategy::kAdaptive;
  if (text == "non-adaptive" || text == "non_adaptive") return Strategy::kNonAdaptive;
  return std::nullopt;
}

}  // namespace graspctl
