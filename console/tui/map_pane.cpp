// The map pane: a campaign's success map in coloured cells (Fig. 5 and 7 of the paper, seen from
// above: offset x to the right, offset y up), one map per object, form and approach; a cursor opens
// the trials of a cell in the query pane.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "console/tui/export_path.hpp"
#include "console/tui/panes.hpp"
#include "controller/errors.hpp"

namespace graspctl::tui {
namespace {

constexpr Style kHeading{ColorPair::kDefault, true};

bool succeeds(int successes, int attempts) {
  return attempts > 0 && 2 * successes >= attempts;
}

Style cell_style(CellClass k) {
  switch (k) {
    case CellClass::kBoth:
      return Style{ColorPair::kCellBoth, true};
    case CellClass::kAdaptiveOnly:
      return Style{ColorPair::kCellAdaptive, true};
    case CellClass::kNonAdaptiveOnly:
      return Style{ColorPair::kCellNonAdaptive, true};
    case CellClass::kNeither:
      return Style{ColorPair::kCellNone, false, false, true};
    case CellClass::kNotRun:
      return kPlain;
  }
  return kPlain;
}

// the grid of one map: cells by column (x) and row (y) index
struct Grid {
  std::vector<double> xs;  // offsets of the columns [mm], ascending
  std::vector<double> ys;  // offsets of the rows [mm], ascending
  std::map<std::pair<int, int>, const MapCell*> cells;
};

std::vector<double> axis(const std::vector<MapCell>& cells, double step, bool x) {
  std::vector<double> values;
  for (const MapCell& c : cells)
    values.push_back(x ? c.x_mm : c.y_mm);
  std::sort(values.begin(), values.end());
  if (values.empty()) return values;
  if (step > 0) {
    // a regular grid from the smallest to the largest offset, gaps included
    const int n = static_cast<int>(std::lround((values.back() - values.front()) / step)) + 1;
    std::vector<double> out;
    for (int i = 0; i < n; ++i)
      out.push_back(values.front() + i * step);
    return out;
  }
  values.erase(std::unique(values.begin(), values.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-6; }),
               values.end());
  return values;
}

int nearest(const std::vector<double>& values, double v) {
  int best = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::abs(values[i] - v) < std::abs(values[static_cast<std::size_t>(best)] - v)) {
      best = static_cast<int>(i);
    }
  }
  return best;
}

Grid make_grid(const SuccessMap& m) {
  Grid g;
  g.xs = axis(m.cells, m.step_mm, true);
  g.ys = axis(m.cells, m.step_mm, false);
  for (const MapCell& c : m.cells)
    g.cells[{nearest(g.xs, c.x_mm), nearest(g.ys, c.y_mm)}] = &c;
  return g;
}

std::string mm(double v) {
  return fmt::format("{:+g}", v == 0.0 ? 0.0 : v);
}

}  // namespace

CellClass classify(const MapCell& cell) noexcept {
  if (cell.adaptive_attempts + cell.non_adaptive_attempts == 0) return CellClass::kNotRun;
  const bool a = succeeds(cell.adaptive_successes, cell.adaptive_attempts);
  const bool n = succeeds(cell.non_adaptive_successes, cell.non_adaptive_attempts);
  if (a && n) return CellClass::kBoth;
  if (a) return CellClass::kAdaptiveOnly;
  if (n) return CellClass::kNonAdaptiveOnly;
  return CellClass::kNeither;
}

std::string cell_glyph(const MapCell& cell) {
  const auto rate = [](int s, int n) { return n > 0 ? static_cast<double>(s) / n : 0.0; };
  const double ra = rate(cell.adaptive_successes, cell.adaptive_attempts);
  const double rn = rate(cell.non_adaptive_successes, cell.non_adaptive_attempts);
  // the class by shape (blocks, letters, dots), so that it reads without colour; the rate by
  // density or case
  switch (classify(cell)) {
    case CellClass::kNotRun:
      return " ";
    case CellClass::kNeither:
      return "·";
    case CellClass::kBoth: {
      const double r = std::min(ra, rn);
      return r >= 0.9 ? "█" : r >= 0.7 ? "▓" : "▒";
    }
    case CellClass::kAdaptiveOnly:
      return ra >= 0.7 ? "A" : "a";
    case CellClass::kNonAdaptiveOnly:
      return rn >= 0.7 ? "N" : "n";
  }
  return " ";
}

namespace {

std::string repeat(const std::string& unit, int n) {
  std::string out;
  for (int i = 0; i < n; ++i)
    out += unit;
  return out;
}

}  // namespace

void MapPane::draw(Canvas& c, int top, int height) {
  const auto snap = app_.db().maps.get();
  if (app_.campaign().empty()) {
    c.put(top + 1, 1, "No campaign selected: choose one in the Campaigns pane.", kDimmed);
    return;
  }
  if (!snap->loaded || snap->campaign != app_.campaign()) {
    c.put(top + 1, 1, "Reading the map of " + app_.campaign() + "...", kDimmed);
    return;
  }
  if (!snap->error.empty()) {
    c.put(top + 1, 1, fit(snap->error, c.cols() - 2), Style{ColorPair::kBad, true});
    return;
  }
  if (snap->maps.empty()) {
    c.put(top + 1, 1, "Campaign " + app_.campaign() + " has no finished trials yet.", kDimmed);
    return;
  }
  map_ = std::clamp(map_, 0, static_cast<int>(snap->maps.size()) - 1);
  const SuccessMap& m = snap->maps[static_cast<std::size_t>(map_)];
  const Grid g = make_grid(m);
  const int nx = static_cast<int>(g.xs.size());
  const int ny = static_cast<int>(g.ys.size());
  // the cursor is an offset: cells that come in later keep it where it was (at first, 0 mm)
  const int cx = nearest(g.xs, cursor_x_mm_);
  const int cy = nearest(g.ys, cursor_y_mm_);

  c.put(top, 1,
        fit(fmt::format("{}: map {} of {}: {}, form {}, {}{}{}", app_.campaign(), map_ + 1,
                        snap->maps.size(), m.object, m.form, m.approach,
                        m.params_label.empty() ? "" : ", " + m.params_label,
                        m.step_mm > 0 ? fmt::format(", step {:g} mm", m.step_mm) : ""),
            c.cols() - 2),
        kHeading);
  int x = c.put(top + 1, 1, "██", cell_style(CellClass::kBoth));
  x = c.put(top + 1, x, " both succeed  ", kPlain);
  x = c.put(top + 1, x, "AA", cell_style(CellClass::kAdaptiveOnly));
  x = c.put(top + 1, x, " only adaptive  ", kPlain);
  x = c.put(top + 1, x, "NN", cell_style(CellClass::kNonAdaptiveOnly));
  x = c.put(top + 1, x, " only non-adaptive  ", kPlain);
  x = c.put(top + 1, x, "··", cell_style(CellClass::kNeither));
  x = c.put(top + 1, x, " neither", kPlain);
  const std::string rates = "   rate: █ ≥90% ▓ ≥70% ▒ ≥50%, A ≥70% a ≥50%";
  if (x + display_width(rates) <= c.cols()) c.put(top + 1, x, rates, kDimmed);

  // the cells as large as the space allows (s rows, 2s columns each, up to 4), scrolled to keep
  // the cursor in view when even one character row per cell does not fit
  const int label_w = 8;
  const int grid_top = top + 2;
  const int rows_room = std::max(1, height - 5);
  const int cols_room = std::max(2, c.cols() - label_w - 2);
  const int scale = std::clamp(std::min(cols_room / (2 * nx), rows_room / ny), 1, 4);
  const int cell_w = 2 * scale;
  const int rows_fit = std::max(1, rows_room / scale);
  const int cols_fit = std::max(1, cols_room / cell_w);
  const int row0 = std::clamp((ny - 1 - cy) - rows_fit / 2, 0, std::max(0, ny - rows_fit));
  const int col0 = std::clamp(cx - cols_fit / 2, 0, std::max(0, nx - cols_fit));
  const int shown_rows = std::min(rows_fit, ny);
  const int shown_cols = std::min(cols_fit, nx);
  for (int r = 0; r < shown_rows; ++r) {
    const int iy = ny - 1 - (row0 + r);  // the largest y at the top
    for (int line = 0; line < scale; ++line) {
      const int y = grid_top + r * scale + line;
      if (line == scale / 2) {
        c.put(y, 0, fmt::format("{:>{}} ", mm(g.ys[static_cast<std::size_t>(iy)]), label_w - 1),
              kDimmed);
      }
      for (int k = 0; k < shown_cols; ++k) {
        const int ix = col0 + k;
        const auto it = g.cells.find({ix, iy});
        const bool cursor = ix == cx && iy == cy;
        const std::string unit = it == g.cells.end() ? " " : cell_glyph(*it->second);
        Style s = it == g.cells.end() ? kPlain : cell_style(classify(*it->second));
        // the cursor in brackets, so that it shows without colour, and in reverse video
        std::string text = repeat(unit, cell_w);
        if (cursor) {
          text = std::string(1, '[');
          text.append(repeat(unit, cell_w - 2)).push_back(']');
          s.reverse = true;
          s.bold = true;
        }
        c.put(y, label_w + cell_w * k, text, s);
      }
    }
  }
  // x labels under the grid: the first and the last column shown
  const int xl = grid_top + shown_rows * scale;
  const int first_end = c.put(xl, label_w, mm(g.xs[static_cast<std::size_t>(col0)]), kDimmed);
  if (shown_cols > 1) {
    const std::string last = mm(g.xs[static_cast<std::size_t>(col0 + shown_cols - 1)]);
    c.put(xl, std::max(first_end + 1, label_w + cell_w * shown_cols - display_width(last)), last,
          kDimmed);
  }
  c.put(xl + 1, label_w, "offset x [mm] →   (offset y [mm] ↑)", kDimmed);

  const auto it = g.cells.find({cx, cy});
  std::string info =
      fmt::format("cursor x {} mm, y {} mm: ", mm(g.xs[static_cast<std::size_t>(cx)]),
                  mm(g.ys[static_cast<std::size_t>(cy)]));
  if (it == g.cells.end()) {
    info += "no trials";
  } else {
    const MapCell& cell = *it->second;
    info += fmt::format("adaptive {}/{}, non-adaptive {}/{}   Enter: its trials",
                        cell.adaptive_successes, cell.adaptive_attempts,
                        cell.non_adaptive_successes, cell.non_adaptive_attempts);
  }
  c.put(std::min(top + height - 1, xl + 2), 1, fit(info, c.cols() - 2), kBold);
}

bool MapPane::handle(const Key& key) {
  using K = Key::Kind;
  const auto snap = app_.db().maps.get();
  const bool have = !snap->maps.empty() && snap->campaign == app_.campaign();
  const SuccessMap* m = have ? &snap->maps[static_cast<std::size_t>(
                                   std::clamp(map_, 0, static_cast<int>(snap->maps.size()) - 1))]
                             : nullptr;
  const Grid g = m != nullptr ? make_grid(*m) : Grid{};
  // moves by a cell of the grid; the cursor keeps the offset it lands on
  const auto move = [&](int dx, int dy) {
    if (g.xs.empty() || g.ys.empty()) return;
    const int nx = static_cast<int>(g.xs.size());
    const int ny = static_cast<int>(g.ys.size());
    const int cx = std::clamp(nearest(g.xs, cursor_x_mm_) + dx, 0, nx - 1);
    const int cy = std::clamp(nearest(g.ys, cursor_y_mm_) + dy, 0, ny - 1);
    cursor_x_mm_ = g.xs[static_cast<std::size_t>(cx)];
    cursor_y_mm_ = g.ys[static_cast<std::size_t>(cy)];
  };
  switch (key.kind) {
    case K::kLeft:
      move(-1, 0);
      return true;
    case K::kRight:
      move(1, 0);
      return true;
    case K::kUp:
      move(0, 1);
      return true;
    case K::kDown:
      move(0, -1);
      return true;
    case K::kHome:
      move(-(1 << 20), 0);
      return true;
    case K::kEnd:
      move(1 << 20, 0);
      return true;
    case K::kPageDown:
    case K::kPageUp: {
      const int n = static_cast<int>(snap->maps.size());
      if (n > 0) map_ = (map_ + (key.kind == K::kPageDown ? 1 : n - 1)) % n;
      cursor_x_mm_ = cursor_y_mm_ = 0.0;  // each map starts at the zero-offset cell
      return true;
    }
    default:
      break;
  }
  if (key.is(U'p')) {
    export_png();
    return true;
  }
  if (key.kind == K::kEnter && m != nullptr) {
    const int cx = nearest(g.xs, cursor_x_mm_);
    const int cy = nearest(g.ys, cursor_y_mm_);
    if (g.cells.find({cx, cy}) == g.cells.end()) {
      app_.message("No trials at this offset.");
      return true;
    }
    // the params column's canonical JSON has no spaces: one condition of the filter
    const std::string filter = fmt::format(
        "object={} form={} approach={} offset_x_mm={:g} offset_y_mm={:g}{}", m->object, m->form,
        m->approach, g.xs[static_cast<std::size_t>(cx)], g.ys[static_cast<std::size_t>(cy)],
        m->params_label.empty() ? "" : " params=" + m->params);
    try {
      app_.pane(App::kQuery).set_filter(filter);
      app_.show(App::kQuery);
    } catch (const Error& e) {
      app_.message(e.what(), true);
    }
    return true;
  }
  return false;
}

void MapPane::export_png() {
  const auto snap = app_.db().maps.get();
  if (app_.campaign().empty() || !snap->loaded || snap->campaign != app_.campaign() ||
      snap->maps.empty()) {
    app_.message("No map to export: choose a campaign with finished trials.", true);
    return;
  }
  const SuccessMap& m = snap->maps[static_cast<std::size_t>(
      std::clamp(map_, 0, static_cast<int>(snap->maps.size()) - 1))];
  MapImageRequest request{app_.campaign(), m.object, m.form, m.approach, {}};
  request.params = m.params;
  // named after the campaign, the setting and the swept values
  const std::string name =
      export_file_name(request.campaign,
                       fmt::format("{}-{}f-{}{}", m.object, m.form, m.approach,
                                   m.params_label.empty() ? "" : " " + m.params_label),
                       ".png");
  app_.prompt(fmt::format("Write the map {}/{}/{}{} as PNG to: ", m.object, m.form, m.approach,
                          m.params_label.empty() ? "" : " (" + m.params_label + ")"),
              (app_.config().export_dir / name).string(),
              [this, request](const std::string& path) mutable {
                check_export_path(path, ".png", "PNG file");
                request.path = path;
                app_.write_or_ask(path, [this, request, path] {
                  app_.db().write_map(request);
                  app_.message("Writing " + path + "...");
                });
              });
}

std::vector<KeyHint> MapPane::hints() const {
  return {{"arrows", "Cell"}, {"PgUp/PgDn", "Map"}, {"Enter", "Trials"}, {"p", "PNG"}};
}

std::vector<KeyHint> MapPane::help() const {
  return {{"arrows", "move the cursor over the cells"},
          {"Home, End", "first, last column"},
          {"PgUp, PgDn", "previous, next map (object, form, approach)"},
          {"Enter", "the trials of the cell under the cursor, in the query pane"},
          {"p", "write the map shown as PNG (the picture of graspctl export map)"}};
}

}  // namespace graspctl::tui
