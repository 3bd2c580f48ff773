// Success maps from known cell data: the colour and opacity at known cell centres, text in the
// title band, the covered areas, byte-identical PNGs for the same data, refusal of bad data; and
// the maps of the engines' cross-check, whose two series are one strategy on ODE and on MuJoCo.
#include "render/success_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "controller/grasp_plan.hpp"
#include "protocol/data_files.hpp"
#include "render/plot.hpp"

namespace graspctl::render {
namespace {

constexpr double kStep = 0.005;  // [m]

// a grid of +-50 mm; the adaptive strategy succeeds within 45 mm, the non-adaptive within 15 mm
// (the paper's 2-finger numbers), with some partial rates at known cells
SuccessMap paper_like_map() {
  SuccessMap map;
  map.title = "glue stick, 2 fingers, top";
  map.step = kStep;
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) {
      MapCell c;
      c.offset = {i * kStep, j * kStep};
      c.adaptive_attempts = 10;
      c.non_adaptive_attempts = 10;
      const double r = c.offset.lpNorm<Eigen::Infinity>();
      c.adaptive_successes = r <= 0.045 + 1e-9 ? 10 : 0;
      c.non_adaptive_successes = r <= 0.015 + 1e-9 ? 10 : 0;
      map.cells.push_back(c);
    }
  }
  map.object = {true, {0.015, 0.015}};
  // two fingertips 120 mm apart, closing along x onto the object's surface
  map.footprints = {{{-0.060, 0.0}, {0.012, 0.008}, 0.0}, {{0.060, 0.0}, {0.012, 0.008}, 0.0}};
  map.trajectories = {{{-0.060, 0.0}, {-0.015, 0.0}}, {{0.060, 0.0}, {0.015, 0.0}}};
  return map;
}

MapCell& cell_at(SuccessMap& map, int i, int j) {
  for (MapCell& c : map.cells) {
    if (std::lround(c.offset.x() / kStep) == i && std::lround(c.offset.y() / kStep) == j) return c;
  }
  throw std::runtime_error("no such cell");
}

int over_white(float c, float a) {
  return static_cast<int>(std::lround(255.0 * (c * a + 1 - a)));
}

// the pixel at a cell's centre compared with its class colour at its opacity over white
void expect_cell(const Image& image, const SuccessMap& map, int i, int j, CellClass k,
                 float opacity) {
  const Eigen::Vector2d p = map_pixel(map, image.width(), image.height(), {i * kStep, j * kStep});
  const Rgba8 px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
  const Color c = cell_color(k);
  EXPECT_NEAR(px.r, over_white(c.r, opacity), 2) << "cell " << i << "," << j;
  EXPECT_NEAR(px.g, over_white(c.g, opacity), 2) << "cell " << i << "," << j;
  EXPECT_NEAR(px.b, over_white(c.b, opacity), 2) << "cell " << i << "," << j;
}

TEST(SuccessMap, ClassesAndOpacityFollowTheTallies) {
  MapCell c;
  EXPECT_EQ(classify(c), CellClass::kNotRun);
  EXPECT_EQ(cell_opacity(c), 0.0f);
  c.adaptive_attempts = 10;
  c.non_adaptive_attempts = 10;
  EXPECT_EQ(classify(c), CellClass::kNeither);
  EXPECT_EQ(cell_opacity(c), 1.0f);
  c.adaptive_successes = 7;
  EXPECT_EQ(classify(c), CellClass::kAdaptiveOnly);
  EXPECT_FLOAT_EQ(cell_opacity(c), 0.7f);
  c.non_adaptive_successes = 4;
  EXPECT_EQ(classify(c), CellClass::kBoth);
  EXPECT_FLOAT_EQ(cell_opacity(c), 0.4f);
  c.adaptive_successes = 0;
  EXPECT_EQ(classify(c), CellClass::kNonAdaptiveOnly);
  EXPECT_FLOAT_EQ(cell_opacity(c), 0.4f);
}

TEST(SuccessMap, PixelsAtKnownCellCentres) {
  SuccessMap map = paper_like_map();
  // partial rates at cells away from the outline, the footprints and the arrows
  cell_at(map, 6, 6).adaptive_successes = 7;       // only adaptive, 70%
  cell_at(map, -2, 2).non_adaptive_successes = 3;  // both, min(100%, 30%)
  cell_at(map, 2, -9).non_adaptive_successes = 4;  // only non-adaptive, 40%
  cell_at(map, 2, -9).adaptive_successes = 0;
  cell_at(map, 3, -3).adaptive_successes = 5;  // both, min(50%, 100%)
  const Image image = render_success_map(map, 800, 800);
  expect_cell(image, map, -2, -2, CellClass::kBoth, 1.0f);
  expect_cell(image, map, 7, 6, CellClass::kAdaptiveOnly, 1.0f);
  expect_cell(image, map, 6, 6, CellClass::kAdaptiveOnly, 0.7f);
  expect_cell(image, map, -2, 2, CellClass::kBoth, 0.3f);
  expect_cell(image, map, 2, -9, CellClass::kNonAdaptiveOnly, 0.4f);
  expect_cell(image, map, 3, -3, CellClass::kBoth, 0.5f);
  // outside 45 mm nothing succeeds: grey, told apart from the white of a cell not run
  expect_cell(image, map, 10, 10, CellClass::kNeither, 1.0f);
}

TEST(SuccessMap, RandomTalliesLandAtTheirCells) {
  // seeded random tallies on a small grid, checked cell by cell
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> successes(0, 10);
  for (int round = 0; round < 3; ++round) {
    SuccessMap map;
    map.title = "random";
    map.step = 0.01;
    map.object = {true, {0.001, 0.001}};
    for (int i = -3; i <= 3; ++i) {
      for (int j = -3; j <= 3; ++j) {
        MapCell c;
        c.offset = {i * 0.01, j * 0.01};
        c.adaptive_attempts = 10;
        c.non_adaptive_attempts = 10;
        c.adaptive_successes = successes(rng);
        c.non_adaptive_successes = successes(rng);
        map.cells.push_back(c);
      }
    }
    const Image image = render_success_map(map, 600, 640);
    for (const MapCell& c : map.cells) {
      if (c.offset.norm() < 1e-9) continue;  // the object's outline sits at the centre
      const Eigen::Vector2d p = map_pixel(map, 600, 640, c.offset);
      const Rgba8 px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
      const Color k = cell_color(classify(c));
      const float a = cell_opacity(c);
      EXPECT_NEAR(px.r, over_white(k.r, a), 2);
      EXPECT_NEAR(px.g, over_white(k.g, a), 2);
      EXPECT_NEAR(px.b, over_white(k.b, a), 2);
    }
  }
}

TEST(SuccessMap, TitleBandHoldsText) {
  const SuccessMap map = paper_like_map();
  const Image image = render_success_map(map, 1024, 1024);
  // the band spans the top rows; count pixels darker than the band's colour
  int dark = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 1024; ++x)
      dark += image.pixel(x, y).r < 128;
  }
  EXPECT_GT(dark, 300);
  SuccessMap untitled = map;
  untitled.title.clear();
  const Image blank = render_success_map(untitled, 1024, 1024);
  int blank_dark = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 1024; ++x)
      blank_dark += blank.pixel(x, y).r < 128;
  }
  EXPECT_EQ(blank_dark, 0);
}

TEST(SuccessMap, CoveredAreasAndRatio) {
  const SuccessMap map = paper_like_map();
  const CoveredAreas a = covered_areas(map);
  // 19 x 19 cells within 45 mm, 7 x 7 within 15 mm, 25 mm^2 each
  EXPECT_NEAR(a.adaptive, 19 * 19 * kStep * kStep, 1e-12);
  EXPECT_NEAR(a.non_adaptive, 7 * 7 * kStep * kStep, 1e-12);
  EXPECT_NEAR(a.ratio(), 361.0 / 49.0, 1e-12);
  SuccessMap none = map;
  for (MapCell& c : none.cells)
    c.non_adaptive_successes = 0;
  EXPECT_TRUE(std::isnan(covered_areas(none).ratio()));
}

TEST(SuccessMap, SameDataSamePngBytes) {
  const SuccessMap map = paper_like_map();
  const auto a = encode_png(render_success_map(map, 512, 512));
  const auto b = encode_png(render_success_map(map, 512, 512));
  EXPECT_EQ(a, b);
  SuccessMap other = map;
  cell_at(other, 0, 0).non_adaptive_successes = 9;
  EXPECT_NE(encode_png(render_success_map(other, 512, 512)), a);
}

TEST(SuccessMap, BadDataIsRefusedNamingTheField) {
  SuccessMap map = paper_like_map();
  map.cells.clear();
  EXPECT_THROW(render_success_map(map, 400, 400), RenderError);
  map = paper_like_map();
  map.step = 0;
  EXPECT_THROW(render_success_map(map, 400, 400), RenderError);
  map = paper_like_map();
  cell_at(map, 1, 1).adaptive_successes = 11;
  try {
    render_success_map(map, 400, 400);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("(5.0, 5.0) mm"), std::string::npos) << e.what();
  }
  EXPECT_THROW(render_success_map(paper_like_map(), 40, 40), RenderError);  // too small
  EXPECT_THROW(render_map_panel({}, "none", 400, 400), RenderError);
}

std::vector<std::string> labels(const std::vector<LegendEntry>& entries) {
  std::vector<std::string> out;
  for (const LegendEntry& e : entries)
    out.push_back(e.label);
  return out;
}

// A real plan's top view draws the whole fingers of the form at the open posture: three links
// each, from where each starts to the fingertip, and the legend names them.
TEST(SuccessMap, TheFingersOfAPlanAreDrawnWhole) {
  const GraspPlan plan =
      plan_grasp(default_hand_model(), 2, Approach::kTop, ExpectedObject{0.015, 0.11, 0.073});
  SuccessMap map = paper_like_map();
  set_plan_geometry(map, plan);
  ASSERT_EQ(map.links.size(), 6u);
  for (const Footprint& l : map.links) {
    EXPECT_GT(l.half_size.x(), l.half_size.y());  // longer than wide
    EXPECT_DOUBLE_EQ(l.half_size.y(), 0.009);
  }
  const std::vector<std::string> legend = labels(map_legend(map));
  EXPECT_NE(std::find(legend.begin(), legend.end(), "fingers (open)"), legend.end());
}

TEST(SuccessMap, GeometryComesFromThePlansTopView) {
  GraspPlan plan;
  plan.object.radius = 0.025;
  plan.finger_count = 5;
  // fingers 0 and 2 take part, the others are parked
  plan.top_view[0] = {true, {-0.06, 0.01}, 0.009, {-0.06, 0.01}, {-0.034, 0.01}};
  plan.top_view[1] = {false, {0.06, 0.03}, 0.009, {0.06, 0.03}, {0.03, 0.03}};
  plan.top_view[2] = {true, {0.06, -0.01}, 0.009, {0.06, -0.01}, {0.034, -0.01}};
  SuccessMap map = paper_like_map();
  set_plan_geometry(map, plan);
  EXPECT_TRUE(map.object.round);
  EXPECT_DOUBLE_EQ(map.object.half_size.x(), 0.025);
  ASSERT_EQ(map.footprints.size(), 2u);
  ASSERT_EQ(map.trajectories.size(), 2u);
  EXPECT_EQ(map.footprints[1].centre, Eigen::Vector2d(0.06, -0.01));
  EXPECT_DOUBLE_EQ(map.footprints[1].half_size.x(), 0.009);
  EXPECT_EQ(map.trajectories[0].back(), Eigen::Vector2d(-0.034, 0.01));
  // the footprint is drawn grey at its centre, over the empty cells outside the grid
  const Image image = render_success_map(map, 700, 700);
  const Eigen::Vector2d p = map_pixel(map, 700, 700, {0.06, -0.01});
  const Rgba8 px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()) + 6);
  EXPECT_NEAR(px.r, px.g, 3);
  EXPECT_LT(px.r, 230);
  EXPECT_GT(px.r, 120);
}

TEST(SuccessMap, PanelShowsEveryMapSideBySide) {
  std::vector<SuccessMap> maps = {paper_like_map(), paper_like_map(), paper_like_map()};
  maps[1].title = "3 fingers";
  maps[2].title = "5 fingers";
  // the third map has no non-adaptive success at all: no green there
  for (MapCell& c : maps[2].cells)
    c.non_adaptive_successes = 0;
  const Image image = render_map_panel(maps, "paper-fig5", 1500, 600);
  auto count = [&](int x0, int x1, auto pred) {
    int n = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = x0; x < x1; ++x)
        n += pred(image.pixel(x, y));
    }
    return n;
  };
  const auto green = [](Rgba8 p) { return p.g > 140 && p.r < 60 && p.b < 80; };
  const auto red = [](Rgba8 p) { return p.r > 200 && p.g < 60 && p.b < 60; };
  EXPECT_GT(count(0, 500, green), 1000);
  EXPECT_GT(count(500, 1000, green), 1000);
  EXPECT_EQ(count(1000, 1500, green), 0);
  EXPECT_GT(count(1000, 1500, red), 5000);
}

TEST(SuccessMap, SeriesNamesLabelTheLegend) {
  const std::vector<std::string> strategies{"both strategies succeed",
                                            "only adaptive succeeds",
                                            "only non-adaptive succeeds",
                                            "neither succeeds",
                                            "not run",
                                            "expected object",
                                            "fingertip footprints",
                                            "planned trajectories"};
  EXPECT_EQ(labels(map_legend(paper_like_map())), strategies);
  SuccessMap engines = paper_like_map();
  engines.series = {"ODE", "MuJoCo", "both engines"};
  const auto entries = map_legend(engines);
  const std::vector<std::string> expected{"both engines succeed",
                                          "only ODE succeeds",
                                          "only MuJoCo succeeds",
                                          "neither succeeds",
                                          "not run",
                                          "expected object",
                                          "fingertip footprints",
                                          "planned trajectories"};
  EXPECT_EQ(labels(entries), expected);
  // the swatches keep the cells' colours: green, red for the first series, blue for the second
  const auto same = [](Color a, Color b) { return a.r == b.r && a.g == b.g && a.b == b.b; };
  EXPECT_TRUE(same(entries[0].color, cell_color(CellClass::kBoth)));
  EXPECT_TRUE(same(entries[1].color, cell_color(CellClass::kAdaptiveOnly)));
  EXPECT_TRUE(same(entries[2].color, cell_color(CellClass::kNonAdaptiveOnly)));
  // the names change the picture (the legend and the areas line), nothing else of the data
  EXPECT_NE(encode_png(render_success_map(engines, 512, 512)),
            encode_png(render_success_map(paper_like_map(), 512, 512)));
}

TEST(SuccessMap, EnginesCellsAtTheirPixels) {
  // first series: ODE's trials of one strategy, second: MuJoCo's, per offset
  SuccessMap map = paper_like_map();
  map.title = "demo: glue stick, 2 fingers, top, adaptive: ODE vs MuJoCo";
  map.series = {"ODE", "MuJoCo", "both engines"};
  cell_at(map, 6, 6).adaptive_successes = 7;   // only ODE, 70%
  cell_at(map, 2, -9).adaptive_successes = 0;  // only MuJoCo, 40%
  cell_at(map, 2, -9).non_adaptive_successes = 4;
  cell_at(map, -2, 2).non_adaptive_successes = 3;                           // both, min(100%, 30%)
  cell_at(map, -8, -8).adaptive_successes = 0;                              // neither: grey
  cell_at(map, -6, -8) = MapCell{cell_at(map, -6, -8).offset, 0, 0, 0, 0};  // not run: white
  const Image image = render_success_map(map, 900, 800);
  expect_cell(image, map, -2, -2, CellClass::kBoth, 1.0f);
  expect_cell(image, map, 7, 6, CellClass::kAdaptiveOnly, 1.0f);
  expect_cell(image, map, 6, 6, CellClass::kAdaptiveOnly, 0.7f);
  expect_cell(image, map, 2, -9, CellClass::kNonAdaptiveOnly, 0.4f);
  expect_cell(image, map, -2, 2, CellClass::kBoth, 0.3f);
  expect_cell(image, map, -8, -8, CellClass::kNeither, 1.0f);
  const Eigen::Vector2d p = map_pixel(map, 900, 800, {-6 * kStep, -8 * kStep});
  EXPECT_EQ(image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y())),
            (Rgba8{255, 255, 255, 255}));
}

TEST(SuccessMap, PanelRefusesMapsThatNameTheirSeriesApart) {
  std::vector<SuccessMap> maps = {paper_like_map(), paper_like_map()};
  maps[1].series = {"ODE", "MuJoCo", "both engines"};
  try {
    render_map_panel(maps, "mixed", 1000, 600);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("compares ODE and MuJoCo"), std::string::npos) << e.what();
  }
  maps[0].series = maps[1].series;
  EXPECT_NO_THROW(render_map_panel(maps, "engines", 1000, 600));
}

}  // namespace
}  // namespace graspctl::render
