// The query pane: the trial_results rows of the selected campaign, filtered by any column,
// scrolled both ways, exported as CSV.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "console/tui/export_path.hpp"
#include "console/tui/panes.hpp"
#include "controller/errors.hpp"
#include "controller/output_file.hpp"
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
  const auto data = app_.db().trials.get();
  if (!data->loaded && !text.empty()) {
    throw ConfigError("the trials are still being read; filter again in a moment");
  }
  filter_ = Filter::parse(text, data->table.columns);
  filter_columns_ = data->table.columns;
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
  const auto sorted = std::find(table.columns.begin(), table.columns.end(), sort_column_);
  if (!sort_column_.empty() && sorted != table.columns.end()) {
    sort_rows(out, static_cast<std::size_t>(sorted - table.columns.begin()), sort_descending_);
  }
  return out;
}

namespace {

// a column's width: its values' (all rows that pass the filter), its name's up to 12 columns, at
// most a third of the screen
std::vector<int> column_widths(const Table& t,
                               const std::vector<const std::vector<std::string>*>& rows,
                               int screen) {
  const int most = std::max(8, screen / 3);
  std::vector<int> width(t.columns.size(), 1);
  for (std::size_t k = 0; k < t.columns.size(); ++k) {
    width[k] = std::min(display_width(t.columns[k]), 12);
    for (const auto* row : rows) {
      if (k < row->size()) width[k] = std::max(width[k], display_width((*row)[k]));
    }
    width[k] = std::min(width[k] + 1, most) - 1;  // room for the sort mark
  }
  return width;
}

}  // namespace

void QueryPane::draw(Canvas& c, int top, int height) {
  const auto data = app_.db().trials.get();
  if (app_.campaign().empty()) {
    c.put(top + 1, 1, "No campaign selected: choose one in the Campaigns pane.", kDimmed);
    return;
  }
  if (!data->loaded || data->campaign != app_.campaign()) {
    c.put(top + 1, 1, "Reading the trials of " + app_.campaign() + "...", kDimmed);
    return;
  }
  if (!data->error.empty()) {
    c.put(top + 1, 1, fit(data->error, c.cols() - 2), Style{ColorPair::kBad, true});
    return;
  }
  const Table& t = data->table;
  const auto shown = rows(t);
  cursor_.set_count(static_cast<int>(shown.size()));
  cursor_.set_page(height - 2);
  order_ = triage_order(t.columns);
  const int ncol = static_cast<int>(order_.size());
  if (ncol == 0) return;
  column_ = std::clamp(column_, 0, ncol - 1);
  const std::vector<int> width = column_widths(t, shown, c.cols());
  const auto w = [&](int i) { return width[order_[static_cast<std::size_t>(i)]] + 1; };
  // scroll so that the column cursor shows, and no further than the last column needs
  first_column_ = std::min(first_column_, column_);
  const auto fits = [&](int from, int to) {
    int x = 0;
    for (int i = from; i <= to; ++i)
      x += w(i) + 1;
    return x <= c.cols();
  };
  while (first_column_ < column_ && !fits(first_column_, column_))
    ++first_column_;
  while (first_column_ > 0 && fits(first_column_ - 1, ncol - 1))
    --first_column_;

  const auto outcome_col = static_cast<std::size_t>(
      std::find(t.columns.begin(), t.columns.end(), "outcome") - t.columns.begin());
  const auto line = [&](const std::vector<std::string>& values, int y, Style style, bool header) {
    int x = 0;
    for (int i = first_column_; i < ncol && x < c.cols(); ++i) {
      const std::size_t k = order_[static_cast<std::size_t>(i)];
      std::string v = k < values.size() ? values[k] : "";
      if (header && t.columns[k] == sort_column_) v.append(sort_descending_ ? "↓" : "↑");
      Style s = style;
      if (!header && k == outcome_col && style == kPlain) s = outcome_style(v);
      // the column cursor: its heading in reverse video
      if (header && i == column_) s.reverse = true;
      x = c.put(y, x, fit(v, w(i)), s);
      x = c.put(y, x, " ", style);
    }
    if (style == kCursor) c.fill(y, x, c.cols() - x, style);
  };
  line(t.columns, top, kHeading, true);
  for (int i = 0; i < cursor_.page() && cursor_.top() + i < cursor_.count(); ++i) {
    const int index = cursor_.top() + i;
    line(*shown[static_cast<std::size_t>(index)], top + 1 + i,
         index == cursor_.selected() ? kCursor : kPlain, false);
  }
  // the count and the filter first, then the column cursor and the sort: short enough for 80
  // columns
  std::string foot =
      fmt::format("{} of {} trials of {}", shown.size(), t.rows.size(), app_.campaign());
  if (!filter_.empty()) foot += "   filter: " + filter_.text();
  foot += fmt::format("   column {}/{}", column_ + 1, ncol);
  if (!sort_column_.empty())
    foot += fmt::format("   sort: {} {}", sort_column_, sort_descending_ ? "↓" : "↑");
  c.put(top + height - 1, 1, fit(foot, c.cols() - 2), kDimmed);
  if (detail_ && !shown.empty()) {
    draw_detail(c, top, height, t, *shown[static_cast<std::size_t>(cursor_.selected())]);
  } else {
    detail_ = false;
  }
}

void QueryPane::draw_detail(Canvas& c, int top, int height, const Table& t,
                            const std::vector<std::string>& row) {
  const Style box{ColorPair::kDefault, false, true};
  int name_w = 0;
  for (const std::string& name : t.columns)
    name_w = std::max(name_w, display_width(name));
  const int n = static_cast<int>(order_.size());
  const int lines = std::max(1, height - 3);  // the box's lines for columns
  detail_top_ = std::clamp(detail_top_, 0, std::max(0, n - lines));
  for (int i = 0; i < height; ++i)
    c.fill(top + i, 0, c.cols(), box);
  c.put(top, 2,
        fit(fmt::format("Trial {} of {}: every column ({}-{} of {}; Up/Down scroll, Left/Right "
                        "trial, Esc closes)",
                        cursor_.selected() + 1, cursor_.count(), detail_top_ + 1,
                        std::min(n, detail_top_ + lines), n),
            c.cols() - 4),
        Style{ColorPair::kDefault, true, true});
  for (int i = 0; i < lines && detail_top_ + i < n; ++i) {
    const std::size_t k =
        order_[static_cast<std::size_t>(detail_top_) + static_cast<std::size_t>(i)];
    const std::string v = k < row.size() ? row[k] : "";
    c.put(top + 1 + i, 2, fit(fmt::format("{:<{}}  {}", t.columns[k], name_w, v), c.cols() - 4),
          box);
  }
}

bool QueryPane::handle_detail(const Key& key) {
  using K = Key::Kind;
  switch (key.kind) {
    case K::kUp:
      --detail_top_;
      return true;
    case K::kDown:
      ++detail_top_;
      return true;
    case K::kPageUp:
      detail_top_ -= 10;
      return true;
    case K::kPageDown:
      detail_top_ += 10;
      return true;
    case K::kLeft:  // the previous and the next trial of the table, in the same view
      cursor_.handle(Key::of(K::kUp));
      return true;
    case K::kRight:
      cursor_.handle(Key::of(K::kDown));
      return true;
    case K::kEscape:
    case K::kEnter:
      detail_ = false;
      return true;
    default:
      return key.kind != K::kTab && key.kind != K::kBackTab && !key.is(U'q');
  }
}

bool QueryPane::handle(const Key& key) {
  using K = Key::Kind;
  if (detail_) return handle_detail(key);
  switch (key.kind) {
    case K::kLeft:
      column_ = std::max(0, column_ - 1);
      return true;
    case K::kRight:
      ++column_;  // clamped when drawn
      return true;
    case K::kHome:
      column_ = 0;
      return true;
    case K::kEnd:
      column_ = 1 << 20;
      return true;
    case K::kEnter:
      detail_ = cursor_.count() > 0;
      detail_top_ = 0;
      return true;
    default:
      break;
  }
  if (cursor_.handle(key)) return true;
  if (key.is(U'o') && !order_.empty()) {
    // ascending, then descending, then the database's order again
    const auto data = app_.db().trials.get();
    const std::size_t k = order_[static_cast<std::size_t>(
        std::clamp(column_, 0, static_cast<int>(order_.size()) - 1))];
    if (k >= data->table.columns.size()) return true;
    const std::string& name = data->table.columns[k];
    if (sort_column_ != name) {
      sort_column_ = name;
      sort_descending_ = false;
    } else if (!sort_descending_) {
      sort_descending_ = true;
    } else {
      sort_column_.clear();
    }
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
    // named after the campaign and the filter
    const std::string name = export_file_name(app_.campaign(), filter_.text(), ".csv");
    const std::string initial = (app_.config().export_dir / name).string();
    app_.prompt("Export the table as CSV to: ", initial, [this](const std::string& path) {
      check_export_path(path, ".csv", "CSV file");
      app_.write_or_ask(path, [this, path] { export_csv(path); });
    });
    return true;
  }
  return false;
}

void QueryPane::export_csv(const std::string& path) {
  check_command_files({{CommandFile::Kind::kDatabase, "the database", app_.config().db_path},
                       {CommandFile::Kind::kOutput, "the CSV file", path, OutputFormat::kCsv}});
  const auto data = app_.db().trials.get();
  const auto shown = rows(data->table);
  std::string csv;
  const auto line = [&csv](const std::vector<std::string>& fields) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (k > 0) csv += ',';
      csv += csv_field(fields[k]);
    }
    csv += "\n";
  };
  line(data->table.columns);
  for (const auto* row : shown)
    line(*row);
  write_output_file(path, csv, OutputFormat::kCsv);
  app_.log().write(fmt::format("exported {} trials to {}", shown.size(), path));
  app_.message(fmt::format("Exported {} trials to {}.", shown.size(), path));
}

std::vector<KeyHint> QueryPane::hints() const {
  if (detail_) return {{"↑↓", "Scroll"}, {"←→", "Trial"}, {"Esc", "Close"}};
  const auto data = app_.db().trials.get();
  const bool none = !data->loaded || rows(data->table).empty();
  std::vector<KeyHint> out{{"←→", "Column", none},
                           {"o", "Sort", none},
                           {"Enter", "Row", none},
                           {"c", "CSV", none},
                           {"p", "Map PNG", none}};
  if (!filter_.empty()) out.push_back({"Esc", "Clear"});
  return out;
}

std::vector<KeyHint> QueryPane::help() const {
  return {{"/",
           "a new filter: column=value, != < <= > >=, column~text (a part), or a bare word (a "
           "whole value)"},
          {"Esc", "clear the filter"},
          {"Left, Right", "move the column cursor (the key columns come first)"},
          {"Home, End", "the first, the last column"},
          {"Up, Down, PgUp, PgDn", "move the row cursor"},
          {"o", "sort by the column under the cursor: ascending, descending, unsorted"},
          {"Enter", "every column of the row under the cursor (Esc closes)"},
          {"c", "export the rows shown as CSV"},
          {"p", "write the map pane's current map as PNG"}};
}

}  // namespace graspctl::tui
