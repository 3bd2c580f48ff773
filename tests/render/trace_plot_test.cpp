// The Fig. 3/4-style trace plot: real text in the title band, each series drawn in each of the
// three plots, the same trace gives the same bytes, malformed traces are refused.
#include "render/trace_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "render/plot.hpp"

namespace graspctl::render {
namespace {

// two grasp springs settling from 90 and 80 mm to the 50 mm rest length with eq. (4)'s force and
// a damping force -d dl/dt (220 N/m, 100 Ns/m), and a collision spring that never engages
TraceData settling_trace() {
  TraceData t;
  t.title = "three fingers, thumb pushed";
  t.springs = {{"thumb\u2013index", false, {}, {}, {}, {}},
               {"thumb\u2013middle", false, {}, {}, {}, {}},
               {"index\u2013middle", true, {}, {}, {}, {}}};
  const double l0[] = {0.09, 0.08, 0.04};
  for (int i = 0; i <= 2000; ++i) {
    const double time = i * 1e-3;
    t.time.push_back(time);
    for (int s = 0; s < 3; ++s) {
      SpringTrace& sp = t.springs[static_cast<std::size_t>(s)];
      const double rest = sp.collision ? 0.03 : 0.05;
      const double l = rest + (l0[s] - rest) * std::exp(-time / 0.3);
      const double dl = -(l0[s] - rest) / 0.3 * std::exp(-time / 0.3);
      sp.length.push_back(l);
      sp.rest_length.push_back(rest);
      sp.force.push_back(sp.collision ? 0.0 : -220 * (l - rest));
      sp.damping_force.push_back(-100 * dl);
    }
  }
  return t;
}

bool near_color(Rgba8 p, Color c, int tol) {
  return std::abs(p.r - 255 * c.r) <= tol && std::abs(p.g - 255 * c.g) <= tol &&
         std::abs(p.b - 255 * c.b) <= tol;
}

TEST(TracePlot, EveryPlotShowsEverySeriesAndTheTitleHasText) {
  const TraceData trace = settling_trace();
  const Image image = render_trace_plot(trace, 900, 1000);
  // the title band: dark text pixels in the top rows
  int dark = 0;
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 900; ++x)
      dark += image.pixel(x, y).r < 128;
  }
  EXPECT_GT(dark, 200);
  // each third of the picture holds the first two series' colours (lines and legend swatches)
  for (int third = 0; third < 3; ++third) {
    for (int s = 0; s < 2; ++s) {
      int hits = 0;
      for (int y = third * 333 + 40; y < (third + 1) * 333; ++y) {
        for (int x = 0; x < 900; ++x)
          hits += near_color(image.pixel(x, y), palette::kSeries[s], 30);
      }
      EXPECT_GT(hits, 150) << "plot " << third << " series " << s;
    }
  }
}

TEST(TracePlot, SameTraceSameBytes) {
  const TraceData trace = settling_trace();
  EXPECT_EQ(encode_png(render_trace_plot(trace, 600, 700)),
            encode_png(render_trace_plot(trace, 600, 700)));
  TraceData other = trace;
  other.springs[0].force[1000] += 3.0;
  EXPECT_NE(encode_png(render_trace_plot(other, 600, 700)),
            encode_png(render_trace_plot(trace, 600, 700)));
}

TEST(TracePlot, MalformedTracesAreRefused) {
  TraceData t = settling_trace();
  t.springs[1].force.pop_back();
  try {
    render_trace_plot(t, 600, 700);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("thumb\u2013middle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("force"), std::string::npos) << e.what();
  }
  t = settling_trace();
  t.time[5] = t.time[4];
  EXPECT_THROW(render_trace_plot(t, 600, 700), RenderError);
  t = settling_trace();
  t.springs.clear();
  EXPECT_THROW(render_trace_plot(t, 600, 700), RenderError);
  TraceData empty;
  EXPECT_THROW(render_trace_plot(empty, 600, 700), RenderError);
}

TEST(Ticks, NiceTicksCoverTheRangeWithRoundSteps) {
  const auto t = nice_ticks(-50, 50, 5);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), -40);
  EXPECT_DOUBLE_EQ(t.back(), 40);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 20);
  const auto s = nice_ticks(0, 2.0, 4);
  EXPECT_DOUBLE_EQ(s[1] - s[0], 0.5);
  EXPECT_EQ(format_tick(-0.5, 0.5), "\u22120.5");
  EXPECT_EQ(format_tick(40, 20), "40");
  EXPECT_THROW(nice_ticks(1, 1, 5), RenderError);
  EXPECT_THROW(nice_ticks(0, std::nan(""), 5), RenderError);
}

}  // namespace
}  // namespace graspctl::render
