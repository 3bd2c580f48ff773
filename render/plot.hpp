#pragma once
//! Plotting on a canvas: axes that map data coordinates onto a pixel rectangle, with ticks, tick
//! labels and axis labels; legends; line plots with several series.

#include <string>
#include <vector>

#include "render/canvas.hpp"

namespace graspctl::render {

//! Colours used throughout the pictures.
namespace palette {
inline constexpr Color kWhite{1, 1, 1, 1};
inline constexpr Color kBlack{0, 0, 0, 1};
inline constexpr Color kGrid{0.86f, 0.86f, 0.86f, 1};
inline constexpr Color kText{0.1f, 0.1f, 0.1f, 1};
inline constexpr Color kTitleBand{0.93f, 0.94f, 0.96f, 1};
//! Series colours, in order.
inline constexpr Color kSeries[] = {{0.12f, 0.40f, 0.75f, 1}, {0.85f, 0.37f, 0.0f, 1},
                                    {0.20f, 0.63f, 0.17f, 1}, {0.80f, 0.10f, 0.45f, 1},
                                    {0.45f, 0.30f, 0.65f, 1}, {0.55f, 0.55f, 0.55f, 1},
                                    {0.0f, 0.65f, 0.70f, 1}};
}  // namespace palette

//! Tick positions that are round numbers (1, 2 or 5 times a power of ten) covering [lo, hi],
//! about `target` of them. Throws RenderError when lo or hi is not finite or hi <= lo.
std::vector<double> nice_ticks(double lo, double hi, int target);

//! Formats a tick value with as many decimals as the tick step needs.
std::string format_tick(double value, double step);

//! A data rectangle [x0, x1] x [y0, y1] mapped onto a pixel rectangle, y up.
class Axes {
 public:
  //! Throws RenderError when a range is empty or not finite.
  Axes(Rect pixels, double x0, double x1, double y0, double y1);

  const Rect& pixels() const noexcept { return pixels_; }
  double x0() const noexcept { return x0_; }
  double x1() const noexcept { return x1_; }
  double y0() const noexcept { return y0_; }
  double y1() const noexcept { return y1_; }
  //! Pixel position of a data point.
  Eigen::Vector2d to_pixel(double x, double y) const noexcept;
  //! Pixels per data unit along x and along y.
  double x_scale() const noexcept { return pixels_.w / (x1_ - x0_); }
  double y_scale() const noexcept { return pixels_.h / (y1_ - y0_); }

  //! Draws the frame, grid lines, ticks with labels and the axis labels; font size px [pixels].
  void draw(Canvas& canvas, const std::string& x_label, const std::string& y_label, int px,
            bool grid = true) const;

 private:
  Rect pixels_;
  double x0_, x1_, y0_, y1_;
};

//! One entry of a legend: a filled swatch, a line, an outline or an arrow, and its label.
struct LegendEntry {
  enum class Kind { kSwatch, kLine, kDashed, kOutline, kArrow };
  std::string label;
  Color color;
  Kind kind = Kind::kSwatch;
};

//! Fills the picture's title band, width x height pixels at the top, and centres the title in it
//! in bold at px pixels; returns the band.
Rect draw_title_band(Canvas& canvas, const std::string& title, double width, double height, int px);

//! Height the entries take when laid out in rows that fit into width [pixels], font size px.
double legend_height(const Font& font, double width, const std::vector<LegendEntry>& entries,
                     int px);

//! Lays out the entries in rows that fit into width [pixels], starting at the top-left corner;
//! returns the height used [pixels].
double draw_legend(Canvas& canvas, Eigen::Vector2d top_left, double width,
                   const std::vector<LegendEntry>& entries, int px);

//! One series of a line plot, in data units.
struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  Color color = palette::kSeries[0];
  bool dashed = false;
};

//! A line plot: axes fitted to the data (with a little margin), the series, a legend above the
//! frame. Series with fewer than two points or with x and y of different lengths are refused
//! with RenderError naming the series.
struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
};

//! Draws a line plot into a pixel rectangle of the canvas.
void draw_line_plot(Canvas& canvas, const Rect& area, const LinePlot& plot, int px);

}  // namespace graspctl::render
