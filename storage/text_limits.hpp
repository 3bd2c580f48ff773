#pragma once
//! The longest free texts the database keeps, and the one check every edge applies to them (the
//! campaign file, the command line, the operator's verdict) before the storage applies it again
//! as the last guard. A text over its limit, or with a control character, is refused, never cut.

#include <cstddef>
#include <string>
#include <string_view>

namespace graspctl {

//! A free text field and its limit.
struct TextLimit {
  std::string_view field;  //!< its name in messages
  std::size_t max_bytes;   //!< in UTF-8 bytes
  bool one_line;           //!< no line break or tab either
};

inline constexpr TextLimit kLabelLimit{"label", 200, true};
inline constexpr TextLimit kDescriptionLimit{"description", 4000, false};
inline constexpr TextLimit kOperatorLimit{"operator", 64, true};
inline constexpr TextLimit kNoteLimit{"note", 1000, true};
inline constexpr TextLimit kReasonLimit{"failure reason", 64, true};

//! What is wrong with text as that field ("expected at most 200 bytes, found 52428800"; "holds
//! a control character (byte 0x1b at byte 12)"), or empty when nothing is. A field of several
//! lines may hold line breaks and tabs.
std::string text_problem(const TextLimit& limit, std::string_view text);

}  // namespace graspctl
