#include "render/canvas.hpp"

#include <GL/gl.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace graspctl::render {
namespace {

// points of an ellipse outline, fine enough that no facet is longer than about 2 pixels
std::vector<Eigen::Vector2d> ellipse_points(const Eigen::Vector2d& c, const Eigen::Vector2d& r,
                                            double angle) {
  const double longest = std::max(r.x(), r.y());
  const int n =
      std::clamp(static_cast<int>(std::ceil(2 * std::numbers::pi * longest / 2.0)), 24, 720);
  const double ca = std::cos(angle);
  const double sa = std::sin(angle);
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    const double x = r.x() * std::cos(t);
    const double y = r.y() * std::sin(t);
    pts.emplace_back(c.x() + ca * x - sa * y, c.y() + sa * x + ca * y);
  }
  return pts;
}

// an owned texture name, deleted on every path
class Texture {
 public:
  Texture() { glGenTextures(1, &id_); }
  ~Texture() { glDeleteTextures(1, &id_); }
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  GLuint id() const noexcept { return id_; }

 private:
  GLuint id_ = 0;
};

}  // namespace

Canvas::Canvas(RenderTarget& target, const Font& regular, const Font& bold)
    : target_(target), regular_(regular), bold_(bold) {
  // pixel coordinates, origin top left, y down
  glViewport(0, 0, target.width(), target.height());
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0.0, target.width(), target.height(), 0.0, -1.0, 1.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_LINE_SMOOTH);
}

void Canvas::set_color(Color c) {
  glColor4f(c.r, c.g, c.b, c.a);
}

void Canvas::clear(Color color) {
  glClearColor(color.r, color.g, color.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Canvas::fill_rect(const Rect& r, Color color) {
  set_color(color);
  glBegin(GL_QUADS);
  glVertex2d(r.x, r.y);
  glVertex2d(r.right(), r.y);
  glVertex2d(r.right(), r.bottom());
  glVertex2d(r.x, r.bottom());
  glEnd();
}

void Canvas::stroke_rect(const Rect& r, Color color, double line_width) {
  const Eigen::Vector2d pts[] = {
      {r.x, r.y}, {r.right(), r.y}, {r.right(), r.bottom()}, {r.x, r.bottom()}};
  stroke_polygon(pts, color, line_width);
}

void Canvas::line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Color color,
                  double line_width) {
  const Eigen::Vector2d pts[] = {a, b};
  polyline(pts, color, line_width);
}

void Canvas::polyline(std::span<const Eigen::Vector2d> points, Color color, double line_width) {
  if (points.size() < 2) return;
  set_color(color);
  if (line_width < 1.5) {
    glLineWidth(static_cast<GLfloat>(line_width));
    glBegin(GL_LINE_STRIP);
    for (const auto& p : points)
      glVertex2d(p.x(), p.y());
    glEnd();
    return;
  }
  // wide lines as one quad per segment, slightly lengthened so that joints have no gaps
  const double half = line_width / 2;
  glBegin(GL_QUADS);
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d d = points[i] - points[i - 1];
    const double len = d.norm();
    if (len < 1e-9) continue;
    const Eigen::Vector2d u = d / len;
    const Eigen::Vector2d n(-u.y() * half, u.x() * half);
    const Eigen::Vector2d a = points[i - 1] - u * (i > 1 ? half * 0.5 : 0.0);
    const Eigen::Vector2d b = points[i] + u * (i + 1 < points.size() ? half * 0.5 : 0.0);
    glVertex2d(a.x() + n.x(), a.y() + n.y());
    glVertex2d(b.x() + n.x(), b.y() + n.y());
    glVertex2d(b.x() - n.x(), b.y() - n.y());
    glVertex2d(a.x() - n.x(), a.y() - n.y());
  }
  glEnd();
}

void Canvas::fill_polygon(std::span<const Eigen::Vector2d> points, Color color) {
  if (points.size() < 3) return;
  set_color(color);
  glBegin(GL_POLYGON);
  for (const auto& p : points)
    glVertex2d(p.x(), p.y());
  glEnd();
}

void Canvas::stroke_polygon(std::span<const Eigen::Vector2d> points, Color color,
                            double line_width) {
  if (points.size() < 2) return;
  if (line_width >= 1.5) {
    std::vector<Eigen::Vector2d> closed(points.begin(), points.end());
    closed.push_back(points.front());
    closed.push_back(points[1]);  // so that the first joint is overlapped too
    polyline(closed, color, line_width);
    return;
  }
  set_color(color);
  glLineWidth(static_cast<GLfloat>(line_width));
  glBegin(GL_LINE_LOOP);
  for (const auto& p : points)
    glVertex2d(p.x(), p.y());
  glEnd();
}

void Canvas::fill_ellipse(const Eigen::Vector2d& centre, const Eigen::Vector2d& radii, double angle,
                          Color color) {
  fill_polygon(ellipse_points(centre, radii, angle), color);
}

void Canvas::stroke_ellipse(const Eigen::Vector2d& centre, const Eigen::Vector2d& radii,
                            double angle, Color color, double line_width) {
  // a ring of quads between an inner and an outer ellipse: even width, no overlapping line ends
  const double half = line_width / 2;
  const auto outer = ellipse_points(centre, radii + Eigen::Vector2d::Constant(half), angle);
  const Eigen::Vector2d inner_r = (radii - Eigen::Vector2d::Constant(half)).cwiseMax(0.0);
  // the same number of points on both ellipses
  std::vector<Eigen::Vector2d> inner;
  inner.reserve(outer.size());
  const double ca = std::cos(angle);
  const double sa = std::sin(angle);
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const double t =
        2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(outer.size());
    const double x = inner_r.x() * std::cos(t);
    const double y = inner_r.y() * std::sin(t);
    inner.emplace_back(centre.x() + ca * x - sa * y, centre.y() + sa * x + ca * y);
  }
  set_color(color);
  glBegin(GL_TRIANGLE_STRIP);
  for (std::size_t i = 0; i <= outer.size(); ++i) {
    const std::size_t k = i % outer.size();
    glVertex2d(outer[k].x(), outer[k].y());
    glVertex2d(inner[k].x(), inner[k].y());
  }
  glEnd();
}

void Canvas::arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, Color color,
                   double line_width, double head) {
  const Eigen::Vector2d d = to - from;
  const double len = d.norm();
  if (len < 1e-9) return;
  const Eigen::Vector2d u = d / len;
  const Eigen::Vector2d n(-u.y(), u.x());
  const double h = std::min(head, 0.6 * len);
  // the shaft stops inside the head, so the tip stays sharp
  line(from, to - u * h * 0.8, color, line_width);
  const Eigen::Vector2d base = to - u * h;
  const Eigen::Vector2d tri[] = {to, base + n * h * 0.45, base - n * h * 0.45};
  fill_polygon(tri, color);
}

int Canvas::text_width(std::string_view utf8, int px, bool bold) const {
  return (bold ? bold_ : regular_).text_width(utf8, px);
}

void Canvas::draw_text_bitmap(const TextBitmap& bm, double x, double y, bool vertical,
                              Color color) {
  // coverage as the alpha of a white texture, modulated by the colour
  std::vector<std::uint8_t> rgba(bm.coverage.size() * 4, 255);
  for (std::size_t i = 0; i < bm.coverage.size(); ++i)
    rgba[i * 4 + 3] = bm.coverage[i];
  Texture tex;
  glEnable(GL_TEXTURE_2D);
  glBindTexture(GL_TEXTURE_2D, tex.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, bm.width, bm.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               rgba.data());
  set_color(color);
  // whole pixels, so that texels land exactly on pixels
  const double x0 = std::round(x);
  const double y0 = std::round(y);
  const double w = bm.width;
  const double h = bm.height;
  glBegin(GL_QUADS);
  if (!vertical) {
    glTexCoord2d(0, 0), glVertex2d(x0, y0);
    glTexCoord2d(1, 0), glVertex2d(x0 + w, y0);
    glTexCoord2d(1, 1), glVertex2d(x0 + w, y0 + h);
    glTexCoord2d(0, 1), glVertex2d(x0, y0 + h);
  } else {
    // (x0, y0) is the top-left of the turned box: the text reads upwards
    glTexCoord2d(0, 0), glVertex2d(x0, y0 + w);
    glTexCoord2d(1, 0), glVertex2d(x0, y0);
    glTexCoord2d(1, 1), glVertex2d(x0 + h, y0);
    glTexCoord2d(0, 1), glVertex2d(x0 + h, y0 + w);
  }
  glEnd();
  glDisable(GL_TEXTURE_2D);
}

void Canvas::text(Eigen::Vector2d pos, std::string_view utf8, int px, Color color, HAlign h,
                  VAlign v, bool bold) {
  if (utf8.empty()) return;
  const TextBitmap bm = (bold ? bold_ : regular_).rasterize(utf8, px);
  const int advance = text_width(utf8, px, bold);
  double x = pos.x();
  if (h == HAlign::kCentre) x -= advance / 2.0;
  if (h == HAlign::kRight) x -= advance;
  double y = pos.y();
  switch (v) {
    case VAlign::kTop:
      break;
    case VAlign::kMiddle:
      y -= bm.height / 2.0;
      break;
    case VAlign::kBaseline:
      y -= bm.ascent;
      break;
    case VAlign::kBottom:
      y -= bm.height;
      break;
  }
  draw_text_bitmap(bm, x, y, false, color);
}

void Canvas::text_vertical(Eigen::Vector2d pos, std::string_view utf8, int px, Color color,
                           bool bold) {
  if (utf8.empty()) return;
  const TextBitmap bm = (bold ? bold_ : regular_).rasterize(utf8, px);
  draw_text_bitmap(bm, pos.x() - bm.height / 2.0, pos.y() - bm.width / 2.0, true, color);
}

}  // namespace graspctl::render
