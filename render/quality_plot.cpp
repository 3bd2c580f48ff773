#include "render/quality_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/canvas.hpp"
#include "render/font.hpp"
#include "render/plot.hpp"
#include "render/render_target.hpp"

namespace graspctl::render {
namespace {

struct Range {
  double x0 = std::numeric_limits<double>::infinity();
  double x1 = -std::numeric_limits<double>::infinity();
  double y1 = 0.0;  // epsilon starts at 0
  void add(double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
};

Range data_range(const QualityPlot& plot) {
  Range r;
  for (const QualitySeries& s : plot.series) {
    if (s.offset_mm.size() != s.epsilon.size() || s.median_offset_mm.size() != s.median.size())
      throw RenderError(fmt::format("quality plot '{}', series '{}': lists of different lengths",
                                    plot.title, s.name));
    for (std::size_t i = 0; i < s.offset_mm.size(); ++i)
      r.add(s.offset_mm[i], s.epsilon[i]);
  }
  if (!std::isfinite(r.x0))
    throw RenderError(fmt::format("quality plot '{}': no grasp held", plot.title));
  // a single offset still gets a visible range; epsilon gets 8% headroom
  if (r.x1 - r.x0 < 1e-9) {
    r.x0 -= 5.0;
    r.x1 += 5.0;
  }
  r.y1 = r.y1 > 0.0 ? r.y1 * 1.08 : 1e-3;
  return r;
}

// the median line, in pieces between offsets where a grasp was held
void draw_medians(Canvas& canvas, const Axes& axes, const QualitySeries& s, Color color) {
  std::vector<Eigen::Vector2d> piece;
  const auto flush = [&] {
    if (piece.size() >= 2) canvas.polyline(piece, color, 2.5);
    // a median between offsets where nothing held: a short bar
    if (piece.size() == 1)
      canvas.line(piece[0] - Eigen::Vector2d(8, 0), piece[0] + Eigen::Vector2d(8, 0), color, 2.5);
    piece.clear();
  };
  for (std::size_t i = 0; i < s.median.size(); ++i) {
    if (!std::isfinite(s.median[i])) {
      flush();
      continue;
    }
    piece.push_back(axes.to_pixel(s.median_offset_mm[i], s.median[i]));
  }
  flush();
}

}  // namespace

Image render_quality_plot(const QualityPlot& plot, int width, int height) {
  const Range range = data_range(plot);
  const Font regular(Font::default_file());
  const Font bold(Font::default_file(true));
  auto target = make_render_target(width, height);
  Canvas canvas(*target, regular, bold);
  canvas.clear(palette::kWhite);
  const int px = std::clamp(static_cast<int>(std::lround(std::min(width, height) / 45.0)), 9, 40);
  const Rect band =
      draw_title_band(canvas, plot.title, width, px * 2.6, static_cast<int>(px * 1.1));
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const Color c = palette::kSeries[k % std::size(palette::kSeries)];
    legend.push_back({plot.series[k].name + ": a grasp held", c.with_alpha(0.55f)});
    legend.push_back({plot.series[k].name + ": median", c, LegendEntry::Kind::kLine});
  }
  const double left = px * 6.0;
  const double legend_h =
      draw_legend(canvas, {left, band.bottom() + px * 0.6}, width - left - px, legend, px);
  const Rect frame{left, band.bottom() + px * 1.0 + legend_h, width - left - px * 1.2,
                   height - band.bottom() - px * 1.0 - legend_h - px * 3.6};
  const Axes axes(frame, range.x0 - 2.0, range.x1 + 2.0, 0.0, range.y1);
  axes.draw(canvas, plot.x_label, "Ferrari-Canny epsilon [-]", px);
  const double dot = std::max(2.5, px * 0.28);
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const QualitySeries& s = plot.series[k];
    const Color c = palette::kSeries[k % std::size(palette::kSeries)];
    // the strategies' dots side by side, so that equal values stay visible
    const double shift = (static_cast<double>(k) - 0.5 * (plot.series.size() - 1)) * dot * 1.6;
    for (std::size_t i = 0; i < s.offset_mm.size(); ++i) {
      if (!std::isfinite(s.epsilon[i])) continue;
      const Eigen::Vector2d p = axes.to_pixel(s.offset_mm[i], s.epsilon[i]);
      canvas.fill_ellipse(p + Eigen::Vector2d(shift, 0), {dot, dot}, 0.0, c.with_alpha(0.55f));
    }
    draw_medians(canvas, axes, s, c);
  }
  return target->capture();
}

void write_quality_plot(const QualityPlot& plot, const std::filesystem::path& path, int width,
                        int height) {
  write_png(render_quality_plot(plot, width, height), path);
}

}  // namespace graspctl::render
