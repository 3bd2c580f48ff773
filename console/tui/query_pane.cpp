// The query pane: the trial_results rows of the selected campaign, filtered by any column,
// scrolled both ways, exported as CSV.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "console/tui/panes.hpp"
#include "controller/errors.hpp"
#include "storage/export.hpp"
#include "storage/output_guard.hpp"

namespace graspctl::tui {
namespace {

constexpr Style kHeading{ColorPair::kDefault, true};
constexpr Style kCursor{ColorPair::kSelected};

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string out = "\"";
  for (char ch : v) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

Style outcome_style(const std::string& outcome) {
  if (outcome == "success") return Style{ColorPair::kGood};
  if (outcome == "failure") return Style{ColorPair::kBad};
  if (outcome == "error") return Style{ColorPair::kWarn};
  return kPlain;
}

}  // namespace

void QueryPane::set_filter(const std::string& text) {
  const auto snap = app_.db().trials.get();
  if (!snap->loaded && !text.empty()) {
    throw ConfigError("the trials are still being read; filter again in a moment");
  }
  filter_ = Filter::parse(text, snap->table.columns);
  filter_columns_ = snap->table.columns;
  cursor_.select(0);
}

std::vector<const std::vector<std::string>*> QueryPane::rows(const Table& table) const {
  std::vector<const std::vector<std::string>*> out;
  Filter f = filter_;
  if (filter_columns_ != table.columns) {
    try {
      f = Filter::parse(filter_.text(), table.columns);
    } catch (const Error&) {
      f = Filter{};
    }
  }
  for (const auto& row : table.rows) {
    if (f.matches(row)) out.push_back(&row);
  }
  return out;
}

void QueryPane::draw(Canvas& c, int top, int height) {
  const auto snap = app_.db().trials.get();
  if (app_.campaign().empty()) {
    c.put(top + 1, 1, "No campaign selected: choose one in the Campaigns pane.", kDimmed);
    return;
  }
  if (!snap->loaded || snap->campaign != app_.campaign()) {
    c.put(top + 1, 1, "Reading the trials of " + app_.campaign() + "...", kDimmed);
    return;
  }
  if (!snap->error.empty()) {
    c.put(top + 1, 1, fit(snap->error, c.cols() - 2), Style{ColorPair::kBad, true});
    return;
  }
  const Table& t = snap->table;
  const auto shown = rows(t);
  cursor_.set_count(static_cast<int>(shown.size()));
  cursor_.set_page(height - 2);
  const int ncol = static_cast<int>(t.columns.size());
  first_column_ = std::clamp(first_column_, 0, std::max(0, ncol - 1));

  // widths from the header and the visible rows
  std::vector<int> width(t.columns.size());
  for (std::size_t k = 0; k < t.columns.size(); ++k) {
    width[k] = display_width(t.columns[k]);
    for (int i = 0; i < cursor_.page() && cursor_.top() + i < cursor_.count(); ++i) {
      const auto& row = *shown[static_cast<std::size_t>(cursor_.top() + i)];
      if (k < row.size()) width[k] = std::max(width[k], display_width(row[k]));
    }
    width[k] = std::min(width[k], 20);
  }
  const auto outcome_col =
      std::find(t.columns.begin(), t.columns.end(), "outcome") - t.columns.begin();
  const auto line = [&](const std::vector<std::string>& values, int y, Style style,
                        bool colour_outcome) {
    int x = 0;
    for (int k = first_column_; k < ncol && x < c.cols(); ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      const std::string v = kk < values.size() ? values[kk] : "";
      Style s = style;
      if (colour_outcome && k == outcome_col && style == kPlain) s = outcome_style(v);
      x = c.put(y, x, fit(v, width[kk]) + " ", s);
    }
    if (style == kCursor) c.fill(y, x, c.cols() - x, style);
  };
  line(t.columns, top, kHeading, false);
  for (int i = 0; i < cursor_.page() && cursor_.top() + i < cursor_.count(); ++i) {
    const int index = cursor_.top() + i;
    line(*shown[static_cast<std::size_t>(index)], top + 1 + i,
         index == cursor_.selected() ? kCursor : kPlain, true);
  }
  std::string foot =
      fmt::format("{} of {} trials of {}", shown.size(), t.rows.size(), app_.campaign());
  if (!filter_.empty()) foot += "   filter: " + filter_.text();
  if (first_column_ > 0)
    foot += fmt::format("   columns from {}", t.columns[static_cast<std::size_t>(first_column_)]);
  c.put(top + height - 1, 1, fit(foot, c.cols() - 2), kDimmed);
}

bool QueryPane::handle(const Key& key) {
  using K = Key::Kind;
  if (cursor_.handle(key)) return true;
  if (key.kind == K::kLeft) {
    first_column_ = std::max(0, first_column_ - 1);
    return true;
  }
  if (key.kind == K::kRight) {
    ++first_column_;  // clamped when drawn
    return true;
  }
  if (key.kind == K::kEscape && !filter_.empty()) {
    filter_ = Filter{};
    return true;
  }
  if (key.is(U'p')) {
    // the map of the map pane: the campaign's, the object, form and approach chosen there
    static_cast<MapPane&>(app_.pane(App::kMap)).export_png();
    return true;
  }
  if (key.is(U'c')) {
    const std::string name = app_.campaign().empty() ? "trials" : app_.campaign() + "-trials";
    const std::string initial = (app_.config().export_dir / (name + ".csv")).string();
    app_.prompt("Export the table as CSV to: ", initial,
                [this](const std::string& path) { export_csv(path); });
    return true;
  }
  return false;
}

void QueryPane::export_csv(const std::string& path) {
  if (path.empty()) throw ConfigError("type the path of the CSV file");
  refuse_outputs_over_inputs({{CommandFile::Kind::kDatabase, "the database", app_.config().db_path},
                              {CommandFile::Kind::kOutput, "the CSV file", path}});
  const auto snap = app_.db().trials.get();
  const auto shown = rows(snap->table);
  std::string csv;
  const auto line = [&csv](const std::vector<std::string>& fields) {
    for (std::size_t k = 0; k < fields.size(); ++k)
      csv += (k ? "," : "") + csv_field(fields[k]);
    csv += "\n";
  };
  line(snap->table.columns);
  for (const auto* row : shown)
    line(*row);
  write_file_atomically(path, csv);
  app_.log().write(fmt::format("exported {} trials to {}", shown.size(), path));
  app_.message(fmt::format("Exported {} trials to {}.", shown.size(), path));
}

std::vector<KeyHint> QueryPane::hints() const {
  return {{"←→", "Columns"}, {"c", "CSV"}, {"p", "Map PNG"}, {"Esc", "Clear"}};
}

std::vector<KeyHint> QueryPane::help() const {
  return {{"/", "filter: column=value, != < <= > >=, column~text, or a bare word"},
          {"Esc", "clear the filter"},
          {"Left, Right", "scroll the columns"},
          {"c", "export the rows shown as CSV"},
          {"p", "write the map pane's current map as PNG"}};
}

}  // namespace graspctl::tui
