#include "render/success_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "render/plot.hpp"
#include "render/render_target.hpp"

namespace graspctl::render {
namespace {

constexpr double kMm = 1e3;  // metres to millimetres, at the picture's edge only
constexpr Color kGreen{0.13f, 0.62f, 0.22f, 1};
constexpr Color kRed{0.86f, 0.12f, 0.10f, 1};
constexpr Color kBlue{0.16f, 0.38f, 0.85f, 1};
constexpr Color kNeitherGrey{0.88f, 0.88f, 0.88f, 1};  // lighter than the footprints
constexpr Color kFootprint{0.55f, 0.55f, 0.55f, 0.75f};
constexpr Color kOutline{0.05f, 0.05f, 0.05f, 1};

double rate(int successes, int attempts) {
  return attempts > 0 ? static_cast<double>(successes) / attempts : 0.0;
}

// font size for a picture of that size [pixels]
int font_px(double width, double height) {
  return std::clamp(static_cast<int>(std::lround(std::min(width, height) / 48.0)), 9, 48);
}

// the data range shown [mm]: every cell, the object, the footprints and the trajectories
struct Extent {
  double x0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y0 = std::numeric_limits<double>::infinity();
  double y1 = -std::numeric_limits<double>::infinity();
  void add(Eigen::Vector2d p, double r = 0) {
    x0 = std::min(x0, p.x() - r);
    x1 = std::max(x1, p.x() + r);
    y0 = std::min(y0, p.y() - r);
    y1 = std::max(y1, p.y() + r);
  }
};

Extent map_extent(const SuccessMap& map) {
  Extent e;
  for (const MapCell& c : map.cells)
    e.add(c.offset * kMm, map.step * kMm / 2);
  e.add(Eigen::Vector2d::Zero(), map.object.half_size.maxCoeff() * kMm);
  for (const Footprint& f : map.footprints)
    e.add(f.centre * kMm, f.half_size.maxCoeff() * kMm);
  for (const Footprint& f : map.links)
    e.add(f.centre * kMm, f.half_size.maxCoeff() * kMm);
  for (const auto& t : map.trajectories) {
    for (const auto& p : t)
      e.add(p * kMm);
  }
  // a margin of 4% of the larger side
  const double pad = 0.04 * std::max(e.x1 - e.x0, e.y1 - e.y0);
  e.x0 -= pad;
  e.x1 += pad;
  e.y0 -= pad;
  e.y1 += pad;
  return e;
}

// where each part of a map goes inside its rectangle
struct MapLayout {
  Rect title;
  Axes axes;
  Eigen::Vector2d areas_anchor;
  Rect legend;
};

MapLayout layout_map(const SuccessMap& map, const Rect& rect, int px, double legend_h) {
  const Rect title{rect.x, rect.y, rect.w, px * 2.4};
  const double left = px * 4.6;
  const double right = px * 1.0;
  const double top = title.bottom() + px * 0.8;
  const double below = px * 3.4 + px * 1.8 + (legend_h > 0 ? legend_h + px * 0.4 : 0.0);
  const double avail_w = rect.w - left - right;
  const double avail_h = rect.bottom() - top - below;
  if (avail_w < 20 || avail_h < 20) {
    throw RenderError(
        fmt::format("map '{}': the picture is too small for its labels ({:.0f}x{:.0f} "
                    "pixels left for the plot)",
                    map.title, avail_w, avail_h));
  }
  const Extent e = map_extent(map);
  // equal scale on both axes: a millimetre is as long across as up
  const double scale = std::min(avail_w / (e.x1 - e.x0), avail_h / (e.y1 - e.y0));
  const double w = scale * (e.x1 - e.x0);
  const double h = scale * (e.y1 - e.y0);
  const Rect frame{rect.x + left + (avail_w - w) / 2, top + (avail_h - h) / 2, w, h};
  MapLayout layout{title, Axes(frame, e.x0, e.x1, e.y0, e.y1), {}, {}};
  layout.areas_anchor = {rect.x + rect.w / 2, frame.bottom() + px * 3.4};
  layout.legend = {rect.x + px, frame.bottom() + px * 3.4 + px * 1.8, rect.w - 2 * px, legend_h};
  return layout;
}

std::string format_area(double m2) {
  return fmt::format("{:.0f} mm\u00b2", m2 * kMm * kMm);
}

std::string areas_text(const CoveredAreas& a, const SeriesNames& names) {
  std::string ratio = "ratio n/a";
  if (std::isfinite(a.ratio())) {
    ratio = fmt::format("ratio {:.0f}% ({:+.0f}%)", a.ratio() * 100, (a.ratio() - 1) * 100);
  }
  return fmt::format("covered (\u2265 50%): {} {}, {} {}, {}", names.first, format_area(a.adaptive),
                     names.second, format_area(a.non_adaptive), ratio);
}

// a stadium: a rectangle with semicircular ends, along angle
std::vector<Eigen::Vector2d> stadium(const Axes& axes, const Footprint& f) {
  const double a = f.half_size.x();
  const double b = std::min(f.half_size.y(), a);
  const double straight = a - b;
  const Eigen::Vector2d u(std::cos(f.angle), std::sin(f.angle));
  const Eigen::Vector2d n(-u.y(), u.x());
  std::vector<Eigen::Vector2d> pts;
  constexpr int kArc = 24;
  for (int end = 0; end < 2; ++end) {
    const double sign = end == 0 ? 1.0 : -1.0;
    const Eigen::Vector2d c = f.centre + sign * straight * u;
    for (int i = 0; i <= kArc; ++i) {
      const double t = -std::numbers::pi / 2 + std::numbers::pi * i / kArc;
      const Eigen::Vector2d p = c + sign * (b * std::cos(t) * u) + sign * (b * std::sin(t) * n);
      pts.push_back(axes.to_pixel(p.x() * kMm, p.y() * kMm));
    }
  }
  return pts;
}

void draw_map_body(Canvas& canvas, const MapLayout& layout, const SuccessMap& map, int px) {
  const Axes& axes = layout.axes;
  canvas.fill_rect(axes.pixels(), palette::kWhite);
  // cells: colour by class, opacity by rate
  const double half = map.step * kMm / 2;
  for (const MapCell& c : map.cells) {
    const CellClass k = classify(c);
    if (k == CellClass::kNotRun) continue;
    const Eigen::Vector2d lo = axes.to_pixel(c.offset.x() * kMm - half, c.offset.y() * kMm - half);
    const Eigen::Vector2d hi = axes.to_pixel(c.offset.x() * kMm + half, c.offset.y() * kMm + half);
    canvas.fill_rect({lo.x(), hi.y(), hi.x() - lo.x(), lo.y() - hi.y()},
                     cell_color(k).with_alpha(cell_opacity(c)));
  }
  // the expected object
  const Eigen::Vector2d o = axes.to_pixel(0, 0);
  const Eigen::Vector2d r(map.object.half_size.x() * kMm * axes.x_scale(),
                          map.object.half_size.y() * kMm * axes.y_scale());
  if (map.object.round) {
    canvas.stroke_ellipse(o, {r.x(), r.x()}, 0, kOutline, std::max(2.0, px / 8.0));
  } else {
    canvas.stroke_rect({o.x() - r.x(), o.y() - r.y(), 2 * r.x(), 2 * r.y()}, kOutline,
                       std::max(2.0, px / 8.0));
  }
  // the whole fingers at the open posture, outlined, then the fingertips' footprints
  for (const Footprint& f : map.links)
    canvas.stroke_polygon(stadium(axes, f), kOutline.with_alpha(0.6f), 1);
  for (const Footprint& f : map.footprints) {
    const auto pts = stadium(axes, f);
    canvas.fill_polygon(pts, kFootprint);
    canvas.stroke_polygon(pts, kOutline.with_alpha(0.8f), 1);
  }
  // the planned trajectories, with an arrow head at the planned grasp point
  for (const auto& t : map.trajectories) {
    if (t.size() < 2) continue;
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : t)
      pts.push_back(axes.to_pixel(p.x() * kMm, p.y() * kMm));
    if (pts.size() > 2) {
      canvas.polyline(std::span(pts).first(pts.size() - 1), kOutline, std::max(2.0, px / 8.0));
    }
    canvas.arrow(pts[pts.size() - 2], pts.back(), kOutline, std::max(2.0, px / 8.0), px * 0.9);
  }
  axes.draw(canvas, "x offset [mm]", "y offset [mm]", px, false);
}

}  // namespace

std::vector<LegendEntry> map_legend(const SuccessMap& map) {
  const SeriesNames& n = map.series;
  std::vector<LegendEntry> out = {
      {n.both + " succeed", kGreen, LegendEntry::Kind::kSwatch},
      {"only " + n.first + " succeeds", kRed, LegendEntry::Kind::kSwatch},
      {"only " + n.second + " succeeds", kBlue, LegendEntry::Kind::kSwatch},
      {"neither succeeds", kNeitherGrey, LegendEntry::Kind::kSwatch},
      {"not run", palette::kWhite, LegendEntry::Kind::kSwatch},
      {"expected object", kOutline, LegendEntry::Kind::kOutline}};
  if (!map.links.empty())
    out.push_back({"fingers (open)", kOutline.with_alpha(0.6f), LegendEntry::Kind::kOutline});
  out.push_back({"fingertip footprints", kFootprint, LegendEntry::Kind::kSwatch});
  out.push_back({"planned trajectories", kOutline, LegendEntry::Kind::kArrow});
  return out;
}

CellClass classify(const MapCell& cell) noexcept {
  if (cell.adaptive_attempts + cell.non_adaptive_attempts == 0) return CellClass::kNotRun;
  const bool a = cell.adaptive_successes > 0;
  const bool n = cell.non_adaptive_successes > 0;
  if (a && n) return CellClass::kBoth;
  if (a) return CellClass::kAdaptiveOnly;
  if (n) return CellClass::kNonAdaptiveOnly;
  return CellClass::kNeither;
}

float cell_opacity(const MapCell& cell) noexcept {
  const double ra = rate(cell.adaptive_successes, cell.adaptive_attempts);
  const double rn = rate(cell.non_adaptive_successes, cell.non_adaptive_attempts);
  switch (classify(cell)) {
    case CellClass::kBoth:
      return static_cast<float>(std::min(ra, rn));
    case CellClass::kAdaptiveOnly:
      return static_cast<float>(ra);
    case CellClass::kNonAdaptiveOnly:
      return static_cast<float>(rn);
    case CellClass::kNeither:
      return 1.0f;  // every trial there failed: said outright, not faded
    case CellClass::kNotRun:
      break;
  }
  return 0.0f;
}

Color cell_color(CellClass c) noexcept {
  switch (c) {
    case CellClass::kBoth:
      return kGreen;
    case CellClass::kAdaptiveOnly:
      return kRed;
    case CellClass::kNonAdaptiveOnly:
      return kBlue;
    case CellClass::kNeither:
      return kNeitherGrey;
    case CellClass::kNotRun:
      break;
  }
  return palette::kWhite;
}

void set_plan_geometry(SuccessMap& map, const GraspPlan& plan) {
  map.object = {true, {plan.object.radius, plan.object.radius}};
  map.footprints.clear();
  map.links.clear();
  map.trajectories.clear();
  for (int f = 0; f < plan.finger_count && f < kMaxFingers; ++f) {
    const TopViewFinger& v = plan.top_view[static_cast<std::size_t>(f)];
    if (!v.in_form) continue;
    for (std::size_t l = 0; l < v.link_radius.size(); ++l) {
      const Eigen::Vector2d d = v.chain[l + 1] - v.chain[l];
      if (!(v.link_radius[l] > 0.0)) continue;
      map.links.push_back({0.5 * (v.chain[l] + v.chain[l + 1]),
                           {0.5 * d.norm() + v.link_radius[l], v.link_radius[l]},
                           std::atan2(d.y(), d.x())});
    }
    map.footprints.push_back({v.footprint, {v.footprint_radius, v.footprint_radius}, 0.0});
    map.trajectories.push_back({v.arrow_from, v.arrow_to});
  }
}

double CoveredAreas::ratio() const noexcept {
  return non_adaptive > 0 ? adaptive / non_adaptive : std::numeric_limits<double>::quiet_NaN();
}

CoveredAreas covered_areas(const SuccessMap& map) noexcept {
  CoveredAreas a;
  const double cell = map.step * map.step;
  for (const MapCell& c : map.cells) {
    if (c.adaptive_attempts > 0 && rate(c.adaptive_successes, c.adaptive_attempts) >= 0.5) {
      a.adaptive += cell;
    }
    if (c.non_adaptive_attempts > 0 &&
        rate(c.non_adaptive_successes, c.non_adaptive_attempts) >= 0.5) {
      a.non_adaptive += cell;
    }
  }
  return a;
}

void validate(const SuccessMap& map) {
  if (!std::isfinite(map.step) || map.step <= 0) {
    throw RenderError(
        fmt::format("map '{}': grid step {} m: expected a positive step", map.title, map.step));
  }
  if (map.cells.empty()) {
    throw RenderError(
        fmt::format("map '{}': no cells: the campaign has no finished grid trials "
                    "for this setting",
                    map.title));
  }
  for (const MapCell& c : map.cells) {
    const bool ok = c.offset.allFinite() && c.adaptive_successes >= 0 &&
                    c.adaptive_successes <= c.adaptive_attempts && c.non_adaptive_successes >= 0 &&
                    c.non_adaptive_successes <= c.non_adaptive_attempts;
    if (!ok) {
      throw RenderError(fmt::format(
          "map '{}': cell at ({:.1f}, {:.1f}) mm: expected 0 <= successes <= attempts for both "
          "strategies (found {}/{} and {}/{})",
          map.title, c.offset.x() * kMm, c.offset.y() * kMm, c.adaptive_successes,
          c.adaptive_attempts, c.non_adaptive_successes, c.non_adaptive_attempts));
    }
  }
  if (!map.object.half_size.allFinite() || (map.object.half_size.array() < 0).any()) {
    throw RenderError(
        fmt::format("map '{}': the object's outline must have a size >= 0", map.title));
  }
}

void draw_success_map(Canvas& canvas, const Rect& rect, const SuccessMap& map, int px,
                      bool with_legend) {
  validate(map);
  const auto entries = map_legend(map);
  const double legend_h =
      with_legend ? legend_height(canvas.regular_font(), rect.w - 2 * px, entries, px) : 0.0;
  const MapLayout layout = layout_map(map, rect, px, legend_h);
  canvas.fill_rect(layout.title, palette::kTitleBand);
  // a title too long for the band gets a smaller font, never cut at the picture's edges
  int title_px = static_cast<int>(px * 1.2);
  while (title_px > px / 2 && canvas.text_width(map.title, title_px, true) > rect.w - px)
    --title_px;
  canvas.text(layout.title.centre(), map.title, title_px, palette::kText, HAlign::kCentre,
              VAlign::kMiddle, true);
  draw_map_body(canvas, layout, map, px);
  canvas.text(layout.areas_anchor, areas_text(covered_areas(map), map.series), px, palette::kText,
              HAlign::kCentre, VAlign::kTop);
  if (with_legend)
    draw_legend(canvas, {layout.legend.x, layout.legend.y}, layout.legend.w, entries, px);
}

Eigen::Vector2d map_pixel(const SuccessMap& map, int width, int height, Eigen::Vector2d offset) {
  validate(map);
  const int px = font_px(width, height);
  const Font font(Font::default_file());
  const double legend_h = legend_height(font, width - 2.0 * px, map_legend(map), px);
  const MapLayout layout = layout_map(map, {0, 0, double(width), double(height)}, px, legend_h);
  return layout.axes.to_pixel(offset.x() * kMm, offset.y() * kMm);
}

Image render_success_map(const SuccessMap& map, int width, int height) {
  validate(map);
  const Font regular(Font::default_file());
  const Font bold(Font::default_file(true));
  auto target = make_render_target(width, height);
  Canvas canvas(*target, regular, bold);
  canvas.clear(palette::kWhite);
  draw_success_map(canvas, {0, 0, double(width), double(height)}, map, font_px(width, height),
                   true);
  return target->capture();
}

Image render_map_panel(std::span<const SuccessMap> maps, const std::string& title, int width,
                       int height) {
  if (maps.empty()) throw RenderError("map panel: no maps to show");
  for (const SuccessMap& m : maps) {
    validate(m);
    // one legend says what every map's colours mean
    if (!(m.series == maps.front().series)) {
      throw RenderError(fmt::format(
          "map panel '{}': map '{}' compares {} and {}, map '{}' compares {} and {}: one "
          "legend cannot say both",
          title, maps.front().title, maps.front().series.first, maps.front().series.second, m.title,
          m.series.first, m.series.second));
    }
  }
  const Font regular(Font::default_file());
  const Font bold(Font::default_file(true));
  auto target = make_render_target(width, height);
  Canvas canvas(*target, regular, bold);
  canvas.clear(palette::kWhite);
  const double column = static_cast<double>(width) / static_cast<double>(maps.size());
  // text sized for one column, but never smaller than the whole picture's tenth of that
  const int px = font_px(column, height);
  const Rect band = draw_title_band(canvas, title, width, px * 2.8, static_cast<int>(px * 1.4));
  const auto entries = map_legend(maps.front());
  const double legend_h = legend_height(regular, width - 2.0 * px, entries, px);
  const double legend_y = height - legend_h - px * 0.6;
  for (std::size_t i = 0; i < maps.size(); ++i) {
    const Rect cell{column * static_cast<double>(i), band.bottom() + px * 0.4, column,
                    legend_y - band.bottom() - px * 0.8};
    draw_success_map(canvas, cell, maps[i], px, false);
  }
  draw_legend(canvas, {double(px), legend_y}, width - 2.0 * px, entries, px);
  return target->capture();
}

void write_success_map(const SuccessMap& map, const std::filesystem::path& path, int width,
                       int height) {
  write_png(render_success_map(map, width, height), path);
}

void write_map_panel(std::span<const SuccessMap> maps, const std::string& title,
                     const std::filesystem::path& path, int width, int height) {
  write_png(render_map_panel(maps, title, width, height), path);
}

}  // namespace graspctl::render
