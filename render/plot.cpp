#include "render/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspctl::render {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
    throw RenderError(
        fmt::format("axis range [{}, {}]: expected finite bounds with lo < hi", lo, hi));
  }
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  // the round step whose tick count comes closest to the target
  double step = mag;
  double best = std::numeric_limits<double>::infinity();
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double miss = std::abs((hi - lo) / (m * mag) - target);
    if (miss < best) {
      best = miss;
      step = m * mag;
    }
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  // a minus sign, not a hyphen
  std::string text = fmt::format("{:.{}f}", std::abs(value), decimals);
  if (value < 0 && text.find_first_not_of("0.") != std::string::npos) text = "\u2212" + text;
  return text;
}

Axes::Axes(Rect pixels, double x0, double x1, double y0, double y1)
    : pixels_(pixels), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
  for (double v : {x0, x1, y0, y1}) {
    if (!std::isfinite(v)) throw RenderError("axis range: bounds must be finite");
  }
  if (!(x1 > x0) || !(y1 > y0)) {
    throw RenderError(
        fmt::format("axis ranges [{}, {}] x [{}, {}]: each must be non-empty", x0, x1, y0, y1));
  }
  if (pixels.w <= 0 || pixels.h <= 0) throw RenderError("axes: the plot area has no size");
}

Eigen::Vector2d Axes::to_pixel(double x, double y) const noexcept {
  return {pixels_.x + (x - x0_) * x_scale(), pixels_.bottom() - (y - y0_) * y_scale()};
}

void Axes::draw(Canvas& canvas, const std::string& x_label, const std::string& y_label, int px,
                bool grid) const {
  const auto xt = nice_ticks(x0_, x1_, std::max(3, static_cast<int>(pixels_.w / (px * 5))));
  const auto yt = nice_ticks(y0_, y1_, std::max(3, static_cast<int>(pixels_.h / (px * 3))));
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  const double tick = px * 0.4;
  if (grid) {
    for (double t : xt) {
      const double x = to_pixel(t, 0).x();
      canvas.line({x, pixels_.y}, {x, pixels_.bottom()}, palette::kGrid, 1);
    }
    for (double t : yt) {
      const double y = to_pixel(0, t).y();
      canvas.line({pixels_.x, y}, {pixels_.right(), y}, palette::kGrid, 1);
    }
  }
  int widest = 0;
  for (double t : xt) {
    const double x = to_pixel(t, 0).x();
    canvas.line({x, pixels_.bottom()}, {x, pixels_.bottom() + tick}, palette::kBlack, 1);
    canvas.text({x, pixels_.bottom() + tick + 2}, format_tick(t, xs), px, palette::kText,
                HAlign::kCentre, VAlign::kTop);
  }
  for (double t : yt) {
    const double y = to_pixel(0, t).y();
    canvas.line({pixels_.x - tick, y}, {pixels_.x, y}, palette::kBlack, 1);
    const std::string label = format_tick(t, ys);
    widest = std::max(widest, canvas.text_width(label, px));
    canvas.text({pixels_.x - tick - 3, y}, label, px, palette::kText, HAlign::kRight,
                VAlign::kMiddle);
  }
  canvas.stroke_rect(pixels_, palette::kBlack, 1);
  canvas.text({pixels_.x + pixels_.w / 2, pixels_.bottom() + tick + 4 + px * 1.3}, x_label, px,
              palette::kText, HAlign::kCentre, VAlign::kTop);
  canvas.text_vertical({pixels_.x - tick - 8 - widest - px * 0.7, pixels_.y + pixels_.h / 2},
                       y_label, px, palette::kText);
}

namespace {

// the top-left corner of every entry's box, and the height of the whole legend
template <class Width>
double layout_legend(double x_left, double y_top, double width,
                     const std::vector<LegendEntry>& entries, int px, Width text_width,
                     std::vector<Eigen::Vector2d>* corners) {
  const double swatch = px * 1.2;
  const double gap = px * 1.2;
  const double row_h = px * 1.7;
  double x = x_left;
  double y = y_top;
  for (const LegendEntry& e : entries) {
    const double w = swatch + px * 0.5 + text_width(e.label) + gap;
    if (x > x_left && x + w > x_left + width) {
      x = x_left;
      y += row_h;
    }
    if (corners) corners->emplace_back(x, y);
    x += w;
  }
  return entries.empty() ? 0.0 : y + row_h - y_top;
}

}  // namespace

double legend_height(const Font& font, double width, const std::vector<LegendEntry>& entries,
                     int px) {
  return layout_legend(
      0, 0, width, entries, px, [&](const std::string& s) { return font.text_width(s, px); },
      nullptr);
}

double draw_legend(Canvas& canvas, Eigen::Vector2d top_left, double width,
                   const std::vector<LegendEntry>& entries, int px) {
  std::vector<Eigen::Vector2d> corners;
  const double height = layout_legend(
      top_left.x(), top_left.y(), width, entries, px,
      [&](const std::string& s) { return canvas.text_width(s, px); }, &corners);
  const double swatch = px * 1.2;
  const double row_h = px * 1.7;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double x = corners[i].x();
    const double y = corners[i].y();
    const Rect box{x, y + (row_h - swatch) / 2, swatch, swatch};
    switch (e.kind) {
      case LegendEntry::Kind::kSwatch:
        canvas.fill_rect(box, e.color);
        canvas.stroke_rect(box, palette::kBlack.with_alpha(0.5f), 1);
        break;
      case LegendEntry::Kind::kLine:
        canvas.line({box.x, box.centre().y()}, {box.right(), box.centre().y()}, e.color, 2.5);
        break;
      case LegendEntry::Kind::kDashed:
        canvas.line({box.x, box.centre().y()}, {box.x + swatch * 0.4, box.centre().y()}, e.color,
                    2);
        canvas.line({box.right() - swatch * 0.4, box.centre().y()}, {box.right(), box.centre().y()},
                    e.color, 2);
        break;
      case LegendEntry::Kind::kOutline:
        canvas.stroke_ellipse(box.centre(), {swatch / 2, swatch / 2}, 0, e.color, 2);
        break;
      case LegendEntry::Kind::kArrow:
        canvas.arrow({box.x, box.centre().y()}, {box.right(), box.centre().y()}, e.color, 2,
                     swatch * 0.5);
        break;
    }
    canvas.text({box.right() + px * 0.5, y + row_h / 2}, e.label, px, palette::kText, HAlign::kLeft,
                VAlign::kMiddle);
  }
  return height;
}

Rect draw_title_band(Canvas& canvas, const std::string& title, double width, double height,
                     int px) {
  const Rect band{0, 0, width, height};
  canvas.fill_rect(band, palette::kTitleBand);
  canvas.text(band.centre(), title, px, palette::kText, HAlign::kCentre, VAlign::kMiddle, true);
  return band;
}

void draw_line_plot(Canvas& canvas, const Rect& area, const LinePlot& plot, int px) {
  double x0 = std::numeric_limits<double>::infinity();
  double x1 = -x0;
  double y0 = x0;
  double y1 = -x0;
  for (const Series& s : plot.series) {
    if (s.x.size() != s.y.size() || s.x.size() < 2) {
      throw RenderError(fmt::format(
          "plot '{}', series '{}': expected x and y of the same length, at least 2 points "
          "(found {} and {})",
          plot.title, s.name, s.x.size(), s.y.size()));
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (plot.series.empty() || !std::isfinite(x0) || !(x1 > x0)) {
    throw RenderError(fmt::format("plot '{}': no data to plot", plot.title));
  }
  // a flat series still gets a visible range; otherwise 5% headroom
  if (y1 - y0 < 1e-12) {
    const double pad = std::max(std::abs(y0) * 0.1, 1e-3);
    y0 -= pad;
    y1 += pad;
  } else {
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad;
    y1 += pad;
  }
  // title, then the legend, then the frame with room for tick labels and axis labels
  canvas.text({area.x + area.w / 2, area.y}, plot.title, static_cast<int>(px * 1.15),
              palette::kText, HAlign::kCentre, VAlign::kTop, true);
  std::vector<LegendEntry> legend;
  for (const Series& s : plot.series)
    legend.push_back(
        {s.name, s.color, s.dashed ? LegendEntry::Kind::kDashed : LegendEntry::Kind::kLine});
  const double left = px * 5.5;
  const double legend_h =
      draw_legend(canvas, {area.x + left, area.y + px * 1.6}, area.w - left - px, legend, px);
  const Rect frame{area.x + left, area.y + px * 1.8 + legend_h, area.w - left - px * 0.8,
                   area.h - px * 1.8 - legend_h - px * 3.4};
  const Axes axes(frame, x0, x1, y0, y1);
  axes.draw(canvas, plot.x_label, plot.y_label, px);
  for (const Series& s : plot.series) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(s.x.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        pts.push_back(axes.to_pixel(s.x[i], s.y[i]));
    }
    if (!s.dashed) {
      canvas.polyline(pts, s.color, 2);
      continue;
    }
    // dashes of about 8 pixels along the polyline
    double run = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const double len = (pts[i] - pts[i - 1]).norm();
      if (static_cast<int>(run / 8) % 2 == 0) canvas.line(pts[i - 1], pts[i], s.color, 1.5);
      run += len;
    }
  }
}

}  // namespace graspctl::render
