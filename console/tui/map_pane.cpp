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

// a line in place of the map while there is none to draw; false when there is one
bool draw_no_map(Canvas& c, int top, const std::string& campaign, const MapsData& data) {
  if (campaign.empty()) {
    c.put(top + 1, 1, "No campaign selected: choose one in the Campaigns pane.", kDimmed);
  } else if (!data.loaded || data.campaign != campaign) {
    c.put(top + 1, 1, "Reading the map of " + campaign + "...", kDimmed);
  } else if (!data.error.empty()) {
    c.put(top + 1, 1, fit(data.error, c.cols() - 2), Style{ColorPair::kBad, true});
  } else if (data.maps.empty()) {
    c.put(top + 1, 1, "Campaign " + campaign + " plans no trials.", kDimmed);
  } else {
    return false;
  }
  return true;
}

void draw_legend(Canvas& c, int y) {
  int x = c.put(y, 1, "██", cell_style(CellClass::kBoth));
  x = c.put(y, x, " both succeed  ", kPlain);
  x = c.put(y, x, "AA", cell_style(CellClass::kAdaptiveOnly));
  x = c.put(y, x, " only adaptive  ", kPlain);
  x = c.put(y, x, "NN", cell_style(CellClass::kNonAdaptiveOnly));
  x = c.put(y, x, " only non-adaptive  ", kPlain);
  x = c.put(y, x, "··", cell_style(CellClass::kNeither));
  x = c.put(y, x, " neither", kPlain);
  const std::string rates = "   rate: █ ≥90% ▓ ≥70% ▒ ≥50%, A ≥70% a ≥50%";
  if (x + display_width(rates) <= c.cols()) c.put(y, x, rates, kDimmed);
}

// which cells are shown where: as large as the space allows (s rows, 2s columns each, up to 4),
// scrolled to keep the cursor in view when even one character row per cell does not fit
struct Layout {
  static constexpr int kLabelWidth = 8;
  int top = 0;  // the grid's first row
  int scale = 1;
  int cell_w = 2;
  int row0 = 0;  // the first row and column shown
  int col0 = 0;
  int rows = 0;  // how many are shown
  int cols = 0;
};

Layout layout(const Canvas& c, int grid_top, int height, const Grid& g, int cx, int cy) {
  const int nx = static_cast<int>(g.xs.size());
  const int ny = static_cast<int>(g.ys.size());
  const int rows_room = std::max(1, height - 5);
  const int cols_room = std::max(2, c.cols() - Layout::kLabelWidth - 2);
  Layout l;
  l.top = grid_top;
  l.scale = std::clamp(std::min(cols_room / (2 * nx), rows_room / ny), 1, 4);
  l.cell_w = 2 * l.scale;
  const int rows_fit = std::max(1, rows_room / l.scale);
  const int cols_fit = std::max(1, cols_room / l.cell_w);
  l.row0 = std::clamp((ny - 1 - cy) - rows_fit / 2, 0, std::max(0, ny - rows_fit));
  l.col0 = std::clamp(cx - cols_fit / 2, 0, std::max(0, nx - cols_fit));
  l.rows = std::min(rows_fit, ny);
  l.cols = std::min(cols_fit, nx);
  return l;
}

// one cell's text: its glyph cell_w times; the cursor in brackets, so that it shows without
// colour, and in reverse video
void draw_cell(Canvas& c, int y, int x, const Layout& l, const MapCell* cell, bool cursor) {
  const std::string unit = cell == nullptr ? " " : cell_glyph(*cell);
  Style s = cell == nullptr ? kPlain : cell_style(classify(*cell));
  std::string text = repeat(unit, l.cell_w);
  if (cursor) {
    text = std::string(1, '[');
    text.append(repeat(unit, l.cell_w - 2)).push_back(']');
    s.reverse = true;
    s.bold = true;
  }
  c.put(y, x, text, s);
}

void draw_cells(Canvas& c, const Layout& l, const Grid& g, int cx, int cy) {
  const int ny = static_cast<int>(g.ys.size());
  for (int r = 0; r < l.rows; ++r) {
    const int iy = ny - 1 - (l.row0 + r);  // the largest y at the top
    for (int line = 0; line < l.scale; ++line) {
      const int y = l.top + r * l.scale + line;
      if (line == l.scale / 2) {
        c.put(
            y, 0,
            fmt::format("{:>{}} ", mm(g.ys[static_cast<std::size_t>(iy)]), Layout::kLabelWidth - 1),
            kDimmed);
      }
      for (int k = 0; k < l.cols; ++k) {
        const int ix = l.col0 + k;
        const auto it = g.cells.find({ix, iy});
        draw_cell(c, y, Layout::kLabelWidth + l.cell_w * k, l,
                  it == g.cells.end() ? nullptr : it->second, ix == cx && iy == cy);
      }
    }
  }
}

// x labels under the grid: the first and the last column shown; returns the row below them
int draw_x_labels(Canvas& c, const Layout& l, const Grid& g) {
  const int xl = l.top + l.rows * l.scale;
  const int left = Layout::kLabelWidth;
  const int first_end = c.put(xl, left, mm(g.xs[static_cast<std::size_t>(l.col0)]), kDimmed);
  if (l.cols > 1) {
    const std::string last = mm(g.xs[static_cast<std::size_t>(l.col0 + l.cols - 1)]);
    c.put(xl, std::max(first_end + 1, left + l.cell_w * l.cols - display_width(last)), last,
          kDimmed);
  }
  c.put(xl + 1, left, "offset x [mm] →   (offset y [mm] ↑)", kDimmed);
  return xl + 2;
}

std::string cursor_info(const Grid& g, int cx, int cy) {
  std::string info =
      fmt::format("cursor x {} mm, y {} mm: ", mm(g.xs[static_cast<std::size_t>(cx)]),
                  mm(g.ys[static_cast<std::size_t>(cy)]));
  const auto it = g.cells.find({cx, cy});
  if (it == g.cells.end()) return info + "no trials";
  const MapCell& cell = *it->second;
  if (classify(cell) == CellClass::kNotRun) return info + "not run yet";
  return info + fmt::format("adaptive {}/{}, non-adaptive {}/{}   Enter: its trials",
                            cell.adaptive_successes, cell.adaptive_attempts,
                            cell.non_adaptive_successes, cell.non_adaptive_attempts);
}

}  // namespace

void MapPane::draw(Canvas& c, int top, int height) {
  const auto data = app_.db().maps.get();
  if (draw_no_map(c, top, app_.campaign(), *data)) return;
  map_ = std::clamp(map_, 0, static_cast<int>(data->maps.size()) - 1);
  const SuccessMap& m = data->maps[static_cast<std::size_t>(map_)];
  const Grid g = make_grid(m);
  // the cursor is an offset: cells that come in later keep it where it was (at first, 0 mm)
  const int cx = nearest(g.xs, cursor_x_mm_);
  const int cy = nearest(g.ys, cursor_y_mm_);

  const bool none_run = std::all_of(m.cells.begin(), m.cells.end(), [](const MapCell& cell) {
    return classify(cell) == CellClass::kNotRun;
  });
  c.put(top, 1,
        fit(fmt::format("{}: map {} of {}: {}, form {}, {}{}{}{}", app_.campaign(), map_ + 1,
                        data->maps.size(), m.object, m.form, m.approach,
                        m.params_label.empty() ? "" : ", " + m.params_label,
                        m.step_mm > 0 ? fmt::format(", step {:g} mm", m.step_mm) : "",
                        none_run ? " (no finished trials yet)" : ""),
            c.cols() - 2),
        kHeading);
  draw_legend(c, top + 1);
  const Layout l = layout(c, top + 2, height, g, cx, cy);
  draw_cells(c, l, g, cx, cy);
  const int below = draw_x_labels(c, l, g);
  c.put(std::min(top + height - 1, below), 1, fit(cursor_info(g, cx, cy), c.cols() - 2), kBold);
}

bool MapPane::handle(const Key& key) {
  using K = Key::Kind;
  const auto data = app_.db().maps.get();
  const bool have = !data->maps.empty() && data->campaign == app_.campaign();
  const SuccessMap* m = have ? &data->maps[static_cast<std::size_t>(
                                   std::clamp(map_, 0, static_cast<int>(data->maps.size()) - 1))]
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
      const int n = static_cast<int>(data->maps.size());
      if (n > 0) map_ = (map_ + (key.kind == K::kPageDown ? 1 : n - 1)) % n;
      cursor_x_mm_ = cursor_y_mm_ = 0.0;  // each map starts at the zero-offset cell
      return true;
    }
    default:
      break;
  }
  if (key.is(U'p') || key.is(U'e')) {
    export_png(key.is(U'e') ? MapImageRequest::Picture::kQuality : MapImageRequest::Picture::kMap);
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

void MapPane::export_png(MapImageRequest::Picture picture) {
  const auto data = app_.db().maps.get();
  if (app_.campaign().empty() || !data->loaded || data->campaign != app_.campaign() ||
      data->maps.empty()) {
    app_.message("No map to export: choose a campaign with finished trials.", true);
    return;
  }
  const SuccessMap& m = data->maps[static_cast<std::size_t>(
      std::clamp(map_, 0, static_cast<int>(data->maps.size()) - 1))];
  const bool quality = picture == MapImageRequest::Picture::kQuality;
  MapImageRequest request;
  request.picture = picture;
  request.campaign = app_.campaign();
  request.object = m.object;
  request.form = m.form;
  request.approach = m.approach;
  request.params = m.params;
  if (quality) {
    request.width = 1200;
    request.height = 800;
  }
  // named after the campaign, the setting and the swept values
  const std::string name = export_file_name(
      request.campaign,
      fmt::format("{}-{}f-{}{}{}", m.object, m.form, m.approach,
                  m.params_label.empty() ? "" : " " + m.params_label, quality ? "-quality" : ""),
      ".png");
  app_.prompt(
      fmt::format("Write the {} {}/{}/{}{} as PNG to: ", quality ? "grasp quality of" : "map",
                  m.object, m.form, m.approach,
                  m.params_label.empty() ? "" : " (" + m.params_label + ")"),
      (app_.config().export_dir / name).string(), [this, request](const std::string& path) mutable {
        check_export_path(path, ".png", "PNG file");
        request.path = path;
        app_.write_or_ask(path, [this, request, path] {
          app_.db().write_map(request);
          app_.message("Writing " + path + "...");
        });
      });
}

std::vector<KeyHint> MapPane::hints() const {
  const auto data = app_.db().maps.get();
  const bool none = data->maps.empty() || data->campaign != app_.campaign();
  return {{"arrows", "Cell", none},
          {"PgUp/PgDn", "Map", none || data->maps.size() < 2},
          {"Enter", "Trials", none},
          {"p", "PNG", none},
          {"e", "Quality PNG", none}};
}

std::vector<KeyHint> MapPane::help() const {
  return {{"arrows", "move the cursor over the cells"},
          {"Home, End", "first, last column"},
          {"PgUp, PgDn", "previous, next map (object, form, approach)"},
          {"Enter", "the trials of the cell under the cursor, in the query pane"},
          {"p", "write the map shown as PNG (the picture of graspctl export map)"},
          {"e",
           "write the grasp quality of the map's setting against the offset as PNG (the "
           "picture of graspctl export quality)"},
          {"colours",
           "green █ both, red A only adaptive, blue N only non-adaptive, · neither, "
           "blank not run (the PNG's)"}};
}

}  // namespace graspctl::tui
