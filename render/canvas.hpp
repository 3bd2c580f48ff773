#pragma once
//! Two-dimensional drawing on a render target, in pixel coordinates with the origin at the top
//! left and y pointing down: filled and outlined shapes with opacity, lines, arrows and text.
//! Every call draws at once through OpenGL's fixed-function pipeline.

#include <Eigen/Core>
#include <span>
#include <string_view>

#include "render/font.hpp"
#include "render/render_target.hpp"

namespace graspctl::render {

//! A colour with opacity, each channel 0 to 1.
struct Color {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 1.0f;
  //! The same colour with opacity alpha.
  Color with_alpha(float alpha) const noexcept { return {r, g, b, alpha}; }
};

//! A rectangle in pixels: top-left corner and size.
struct Rect {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
  double right() const noexcept { return x + w; }
  double bottom() const noexcept { return y + h; }
  Eigen::Vector2d centre() const noexcept { return {x + w / 2, y + h / 2}; }
};

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

//! Draws onto a render target. Fonts are borrowed and must outlive the canvas.
class Canvas {
 public:
  Canvas(RenderTarget& target, const Font& regular, const Font& bold);

  int width() const noexcept { return target_.width(); }
  int height() const noexcept { return target_.height(); }
  RenderTarget& target() noexcept { return target_; }
  //! The regular font, for measuring text before drawing it.
  const Font& regular_font() const noexcept { return regular_; }

  //! Fills the whole picture with an opaque colour.
  void clear(Color color);
  void fill_rect(const Rect& rect, Color color);
  void stroke_rect(const Rect& rect, Color color, double line_width);
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Color color, double line_width);
  //! Connected line segments through the points.
  void polyline(std::span<const Eigen::Vector2d> points, Color color, double line_width);
  //! A filled convex polygon.
  void fill_polygon(std::span<const Eigen::Vector2d> points, Color color);
  void stroke_polygon(std::span<const Eigen::Vector2d> points, Color color, double line_width);
  //! An ellipse with semi-axes radii [pixels], turned by angle [rad] (screen x towards y).
  void fill_ellipse(const Eigen::Vector2d& centre, const Eigen::Vector2d& radii, double angle,
                    Color color);
  void stroke_ellipse(const Eigen::Vector2d& centre, const Eigen::Vector2d& radii, double angle,
                      Color color, double line_width);
  //! A shaft from `from` to `to` with a filled head of length head [pixels] at `to`.
  void arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, Color color, double line_width,
             double head);
  //! Draws a UTF-8 string at size px [pixels]; pos is the anchor given by the alignments.
  void text(Eigen::Vector2d pos, std::string_view utf8, int px, Color color,
            HAlign h = HAlign::kLeft, VAlign v = VAlign::kBaseline, bool bold = false);
  //! The same, turned 90 degrees counter-clockwise (reading upwards), centred on pos.
  void text_vertical(Eigen::Vector2d pos, std::string_view utf8, int px, Color color,
                     bool bold = false);
  int text_width(std::string_view utf8, int px, bool bold = false) const;

 private:
  void set_color(Color c);
  void draw_text_bitmap(const TextBitmap& bm, double x, double y, bool vertical, Color color);

  RenderTarget& target_;
  const Font& regular_;
  const Font& bold_;
};

}  // namespace graspctl::render
