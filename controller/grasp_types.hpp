#pragma once
//! Names shared by the planner, the controller, the simulation and the trial database.

#include <cstdint>
#include <optional>
#include <string_view>

namespace graspctl {

//! Where the hand comes from: above the object (overhead grasp) or beside it (side grasp).
enum class Approach : std::uint8_t { kTop = 0, kSide = 1 };

//! The approach-to-grasp strategy. Adaptive: the first finger in contact goes compliant and the
//! virtual springs draw the others to adjusted grasp points. Non-adaptive (the paper's baseline):
//! every finger keeps driving to its planned grasp point, whatever it touches.
enum class Strategy : std::uint8_t { kAdaptive = 0, kNonAdaptive = 1 };

//! "top" or "side".
const char* to_string(Approach approach) noexcept;
//! "adaptive" or "non_adaptive" (the spelling stored in the database).
const char* to_string(Strategy strategy) noexcept;
//! Accepts "top" and "side".
std::optional<Approach> parse_approach(std::string_view text) noexcept;
//! Accepts "adaptive", "non-adaptive" and "non_adaptive".
std::optional<Strategy> parse_strategy(std::string_view text) noexcept;

}  // namespace graspctl
