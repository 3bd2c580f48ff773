// The OSMesa render target, FreeType text and the 2D canvas: colours and opacity land where they
// are drawn, text puts ink in its box, the same drawing gives the same pixels, misuse is refused.
#include "render/canvas.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>

namespace graspctl::render {
namespace {

struct Fonts {
  Font regular{Font::default_file(false)};
  Font bold{Font::default_file(true)};
};

// blending a colour of opacity a over white, in 8-bit channels
int over_white(float c, float a) {
  return static_cast<int>(std::lround(255.0 * (c * a + 1 - a)));
}

void expect_near_rgb(Rgba8 p, int r, int g, int b, int tol = 2) {
  EXPECT_NEAR(p.r, r, tol);
  EXPECT_NEAR(p.g, g, tol);
  EXPECT_NEAR(p.b, b, tol);
}

// pixels in the rectangle that differ from the background
int ink(const Image& image, const Rect& r, Rgba8 background) {
  int n = 0;
  for (int y = static_cast<int>(r.y); y < static_cast<int>(r.bottom()); ++y) {
    for (int x = static_cast<int>(r.x); x < static_cast<int>(r.right()); ++x) {
      if (image.pixel(x, y) != background) ++n;
    }
  }
  return n;
}

TEST(RenderTarget, ClearAndFilledRectanglesWithOpacity) {
  Fonts fonts;
  auto target = make_render_target(200, 100);
  Canvas canvas(*target, fonts.regular, fonts.bold);
  canvas.clear({1, 1, 1, 1});
  canvas.fill_rect({10, 10, 50, 30}, {1, 0, 0, 1});
  canvas.fill_rect({100, 50, 80, 40}, {0, 0.5f, 1, 0.4f});
  const Image image = target->capture();
  ASSERT_EQ(image.width(), 200);
  ASSERT_EQ(image.height(), 100);
  // rows are top-down: the red rectangle is near the top left
  expect_near_rgb(image.pixel(30, 20), 255, 0, 0, 0);
  expect_near_rgb(image.pixel(5, 5), 255, 255, 255, 0);
  expect_near_rgb(image.pixel(140, 70), over_white(0, 0.4f), over_white(0.5f, 0.4f),
                  over_white(1, 0.4f));
  expect_near_rgb(image.pixel(140, 20), 255, 255, 255, 0);
  EXPECT_EQ(image.pixel(30, 20).a, 255);
}

TEST(RenderTarget, RefusesBadSizesAndASecondTargetOnOneThread) {
  EXPECT_THROW(make_render_target(0, 100), RenderError);
  EXPECT_THROW(make_render_target(100, kMaxImageSide + 1), RenderError);
  auto first = make_render_target(64, 64);
  EXPECT_THROW(make_render_target(64, 64), RenderError);
  // another thread may have its own
  bool other_ok = false;
  std::thread([&] {
    auto t = make_render_target(32, 32);
    other_ok = t->width() == 32;
  }).join();
  EXPECT_TRUE(other_ok);
  first.reset();
  EXPECT_NO_THROW(make_render_target(64, 64));
}

TEST(Font, MissingFileIsAClearError) {
  try {
    Font font("/nonexistent/font.ttf");
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/font.ttf"), std::string::npos);
  }
}

TEST(Font, WiderStringsAreWiderAndBitmapsHoldInk) {
  Fonts fonts;
  const int w1 = fonts.regular.text_width("mm", 20);
  const int w2 = fonts.regular.text_width("mmmm", 20);
  EXPECT_GT(w1, 10);
  EXPECT_NEAR(w2, 2 * w1, 2);
  EXPECT_GT(fonts.regular.text_width("x", 40), fonts.regular.text_width("x", 20));
  const TextBitmap bm = fonts.regular.rasterize("Ag ±5 mm²", 24);
  EXPECT_GT(bm.ascent, 0);
  EXPECT_GT(bm.height, bm.ascent);
  int full = 0;
  for (auto c : bm.coverage)
    full += c > 200;
  EXPECT_GT(full, 30);
  EXPECT_THROW(fonts.regular.rasterize("x", 0), RenderError);
}

TEST(Canvas, TextPutsInkInsideItsBoxOnly) {
  Fonts fonts;
  auto target = make_render_target(300, 120);
  Canvas canvas(*target, fonts.regular, fonts.bold);
  canvas.clear({1, 1, 1, 1});
  canvas.text({150, 30}, "Success map", 24, {0, 0, 0, 1}, HAlign::kCentre, VAlign::kMiddle);
  canvas.text_vertical({20, 80}, "y [mm]", 16, {0, 0, 0, 1});
  const Image image = target->capture();
  const Rgba8 white{255, 255, 255, 255};
  const int w = canvas.text_width("Success map", 24);
  EXPECT_GT(ink(image, {150.0 - w / 2.0 - 1, 10, w + 2.0, 40}, white), 150);
  // nothing to the right of the centred title
  EXPECT_EQ(ink(image, {150.0 + w / 2.0 + 3, 0, 300 - (150.0 + w / 2.0 + 3), 60}, white), 0);
  // the vertical label is taller than it is wide
  EXPECT_GT(ink(image, {8, 40, 26, 80}, white), 40);
  EXPECT_EQ(ink(image, {40, 60, 260, 60}, white), 0);
}

TEST(Canvas, SameDrawingGivesSamePixels) {
  Fonts fonts;
  auto draw = [&] {
    auto target = make_render_target(160, 160);
    Canvas canvas(*target, fonts.regular, fonts.bold);
    canvas.clear({1, 1, 1, 1});
    canvas.fill_ellipse({80, 80}, {50, 30}, 0.3, {0.2f, 0.6f, 0.2f, 0.7f});
    canvas.stroke_ellipse({80, 80}, {60, 60}, 0, {0, 0, 0, 1}, 2);
    canvas.arrow({10, 150}, {150, 10}, {0, 0, 0, 1}, 2, 12);
    canvas.text({5, 20}, "±45 mm", 14, {0, 0, 0, 1});
    return target->capture();
  };
  const Image a = draw();
  const Image b = draw();
  EXPECT_EQ(a.bytes(), b.bytes());
  // the ellipse's colour at its centre, under the arrow's diagonal? no: off the diagonal
  expect_near_rgb(a.pixel(80, 100), over_white(0.2f, 0.7f), over_white(0.6f, 0.7f),
                  over_white(0.2f, 0.7f));
  // the arrow's head is filled black near its tip
  const Rgba8 tip = a.pixel(146, 15);
  EXPECT_LT(tip.r, 80);
}

}  // namespace
}  // namespace graspctl::render
