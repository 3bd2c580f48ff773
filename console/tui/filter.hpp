#pragma once
//! The filter an operator types after '/': space-separated conditions on named columns, all of
//! which must hold. A condition is COLUMN OP VALUE with OP one of = != < <= > >= ~ (~: the value
//! contains the text, ignoring case); = and != compare numbers as numbers when both sides are
//! numbers (so offset_x_mm=10 matches 10.0), text otherwise. A word without an operator matches
//! rows where some column's whole value is that word, ignoring case (or the same number), so that
//! "adaptive" does not find "non_adaptive"; column~text finds a part of a value. Example:
//! "object=glue_stick form=2 outcome!=success".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace graspctl::tui {

struct Condition {
  enum class Op { kEq, kNe, kLt, kLe, kGt, kGe, kContains, kAnyEquals };
  std::string column;  //!< empty for kAnyEquals
  Op op = Op::kEq;
  std::string value;
  bool operator==(const Condition&) const = default;
};

class Filter {
 public:
  Filter() = default;
  //! Parses the text; throws ConfigError naming the condition that is malformed or whose column is
  //! not one of columns.
  static Filter parse(std::string_view text, const std::vector<std::string>& columns);

  //! True when every condition holds for the row (values in the order of the columns given to
  //! parse).
  bool matches(const std::vector<std::string>& row) const;
  bool empty() const noexcept { return conditions_.empty(); }
  const std::vector<Condition>& conditions() const noexcept { return conditions_; }
  const std::string& text() const noexcept { return text_; }

 private:
  struct Bound {
    Condition condition;
    int index = -1;  // column index, -1 for kAnyEquals
  };
  std::string text_;
  std::vector<Condition> conditions_;
  std::vector<Bound> bound_;
};

//! The number in text, if all of it is one.
std::optional<double> parse_number(std::string_view text) noexcept;

}  // namespace graspctl::tui
