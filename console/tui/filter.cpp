#include "console/tui/filter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>

#include "controller/errors.hpp"

namespace graspctl::tui {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool contains_nocase(std::string_view haystack, std::string_view needle) {
  return lower(haystack).find(lower(needle)) != std::string::npos;
}

// a whole value: the same text ignoring case, or the same number (10 is 10.0)
bool same_value(std::string_view cell, std::string_view word) {
  const auto a = parse_number(cell);
  const auto b = parse_number(word);
  if (a && b) return *a == *b;
  return lower(cell) == lower(word);
}

// operators, longest first so that "<=" is not read as "<"
struct OpText {
  std::string_view text;
  Condition::Op op;
};
constexpr OpText kOps[] = {{"!=", Condition::Op::kNe},     {"<=", Condition::Op::kLe},
                           {">=", Condition::Op::kGe},     {"=", Condition::Op::kEq},
                           {"<", Condition::Op::kLt},      {">", Condition::Op::kGt},
                           {"~", Condition::Op::kContains}};

}  // namespace

std::optional<double> parse_number(std::string_view text) noexcept {
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const char* first = text.data();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

Filter Filter::parse(std::string_view text, const std::vector<std::string>& columns) {
  Filter filter;
  filter.text_ = std::string(text);
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && text[pos] == ' ')
      ++pos;
    if (pos >= text.size()) break;
    const std::size_t end = std::min(text.find(' ', pos), text.size());
    const std::string_view word = text.substr(pos, end - pos);
    pos = end;
    // the first operator character in the word splits it
    std::size_t at = std::string_view::npos;
    const OpText* found = nullptr;
    for (std::size_t i = 0; i < word.size() && found == nullptr; ++i) {
      for (const OpText& op : kOps) {
        if (word.substr(i, op.text.size()) == op.text) {
          at = i;
          found = &op;
          break;
        }
      }
    }
    Bound bound;
    if (found == nullptr) {
      bound.condition = Condition{"", Condition::Op::kAnyEquals, std::string(word)};
    } else {
      const std::string column(word.substr(0, at));
      const std::string value(word.substr(at + found->text.size()));
      if (column.empty()) {
        throw ConfigError(
            fmt::format("filter '{}': a column name is missing before '{}'", word, found->text));
      }
      const auto it = std::find(columns.begin(), columns.end(), column);
      if (it == columns.end()) {
        std::string known;
        for (const std::string& c : columns)
          known += (known.empty() ? "" : ", ") + c;
        throw ConfigError(
            fmt::format("filter '{}': no column '{}' (columns: {})", word, column, known));
      }
      if (found->op != Condition::Op::kEq && found->op != Condition::Op::kNe &&
          found->op != Condition::Op::kContains && !parse_number(value)) {
        throw ConfigError(fmt::format("filter '{}': '{}' compares numbers, but '{}' is not one",
                                      word, found->text, value));
      }
      bound.condition = Condition{column, found->op, value};
      bound.index = static_cast<int>(it - columns.begin());
    }
    filter.conditions_.push_back(bound.condition);
    filter.bound_.push_back(std::move(bound));
  }
  return filter;
}

bool Filter::matches(const std::vector<std::string>& row) const {
  using Op = Condition::Op;
  for (const Bound& b : bound_) {
    const Condition& c = b.condition;
    if (c.op == Op::kAnyEquals) {
      if (std::none_of(row.begin(), row.end(),
                       [&](const std::string& v) { return same_value(v, c.value); })) {
        return false;
      }
      continue;
    }
    const std::string& cell =
        b.index < static_cast<int>(row.size()) ? row[static_cast<std::size_t>(b.index)] : "";
    if (c.op == Op::kContains) {
      if (!contains_nocase(cell, c.value)) return false;
      continue;
    }
    const auto lhs = parse_number(cell);
    const auto rhs = parse_number(c.value);
    bool ok = false;
    if (lhs && rhs) {
      switch (c.op) {
        case Op::kEq:
          ok = *lhs == *rhs;
          break;
        case Op::kNe:
          ok = *lhs != *rhs;
          break;
        case Op::kLt:
          ok = *lhs < *rhs;
          break;
        case Op::kLe:
          ok = *lhs <= *rhs;
          break;
        case Op::kGt:
          ok = *lhs > *rhs;
          break;
        case Op::kGe:
          ok = *lhs >= *rhs;
          break;
        default:
          break;
      }
    } else if (c.op == Op::kEq) {
      ok = cell == c.value;
    } else if (c.op == Op::kNe) {
      ok = cell != c.value;
    }  // an order comparison with a text cell (e.g. NULL shown as "") does not hold
    if (!ok) return false;
  }
  return true;
}

}  // namespace graspctl::tui
