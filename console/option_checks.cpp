#include "console/option_checks.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <limits>

namespace graspctl {
namespace {

// the value as a whole number of at most max, or an explanation of why it is not one
std::string whole_number_error(const std::string& text, std::uint64_t min, std::uint64_t max) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < min || v > max)
    return fmt::format("expected a whole number from {} to {}, found '{}'", min, max, text);
  return "";
}

}  // namespace

CLI::Validator not_empty(const std::string& what) {
  return {[what](const std::string& v) {
            return v.empty() ? fmt::format("expected {}, found an empty value", what)
                             : std::string();
          },
          "", "NOT EMPTY"};
}

CLI::Validator positive_whole_number() {
  return {[](const std::string& v) {
            return whole_number_error(v, 1, std::numeric_limits<std::int32_t>::max());
          },
          "", "POSITIVE"};
}

CLI::Validator seed_value() {
  return {[](const std::string& v) {
            return whole_number_error(v, 0, std::numeric_limits<std::int64_t>::max());
          },
          "", "SEED"};
}

}  // namespace graspctl
