// The rules by which the query pane lays out a table: which columns come first, how a cell too
// long for its column is cut, how rows sort.
#include <algorithm>
#include <array>

#include "console/tui/panes.hpp"

namespace graspctl::tui {

std::vector<std::size_t> triage_order(const std::vector<std::string>& columns) {
  // the engine after the key columns: most campaigns run on ODE alone
  static constexpr std::array<std::string_view, 10> kFirst{
      "object",      "form",    "approach",       "strategy",      "offset_x_mm",
      "offset_y_mm", "outcome", "failure_reason", "grasp_epsilon", "engine"};
  std::vector<std::size_t> out;
  for (std::string_view name : kFirst) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it != columns.end()) out.push_back(static_cast<std::size_t>(it - columns.begin()));
  }
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  }
  return out;
}

void sort_rows(std::vector<const std::vector<std::string>*>& rows, std::size_t column,
               bool descending) {
  const auto cell = [column](const std::vector<std::string>* r) -> const std::string& {
    static const std::string kEmpty;
    return column < r->size() ? (*r)[column] : kEmpty;
  };
  // true when a comes before b ascending; empty cells after every value either way
  const auto before = [&](const std::vector<std::string>* a, const std::vector<std::string>* b) {
    const std::string& x = cell(a);
    const std::string& y = cell(b);
    if (x.empty() || y.empty()) return !x.empty() && y.empty();
    const auto nx = parse_number(x);
    const auto ny = parse_number(y);
    if (nx && ny) return descending ? *ny < *nx : *nx < *ny;
    if (nx || ny) return nx.has_value();  // numbers before text
    return descending ? y < x : x < y;
  };
  std::stable_sort(rows.begin(), rows.end(), before);
}

}  // namespace graspctl::tui
