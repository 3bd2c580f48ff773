#include "storage/text_limits.hpp"

#include <fmt/format.h>

namespace graspctl {

std::string text_problem(const TextLimit& limit, std::string_view text) {
  if (text.size() > limit.max_bytes)
    return fmt::format("expected at most {} bytes, found {}", limit.max_bytes, text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const bool allowed_break = !limit.one_line && (c == '\n' || c == '\t' || c == '\r');
    if ((c < 0x20 || c == 0x7f) && !allowed_break)
      return fmt::format("holds a control character (byte {:#04x} at byte {}); expected {}", c,
                         i + 1, limit.one_line ? "one line of text" : "text");
  }
  return {};
}

}  // namespace graspctl
