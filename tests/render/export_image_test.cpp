// graspctl export map|panel through the real binary, on database files with known cell outcomes:
// the colour and opacity at known cell centres, byte-identical files for the same data, and bad
// input refused with exit status 2 and no file left behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "controller/grasp_plan.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "render/success_map.hpp"
#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/process.hpp"
#include "tests/support/trial_builders.hpp"

namespace graspctl {
namespace {

using render::CellClass;
using test::run_graspctl;
using test::TempDir;
namespace fs = std::filesystem;

constexpr double kStep = 5.0;  // [mm]

// the known outcome of one trial: on a grid x, y in {-10 .. 10} mm, two repetitions per strategy
// the adaptive strategy succeeds everywhere except at x = 10 (once of two at y = 10); the
// non-adaptive one only within 5 mm, plus at (-10, -10) where it succeeds once and the adaptive
// one does not at all
bool succeeds(const std::string& strategy, double x, double y, int rep) {
  if (x == -10 && y == -10) return strategy == "non_adaptive" && rep == 0;
  if (strategy == "adaptive") return x < 10 || (y == 10 && rep == 0);
  return std::abs(x) <= 5 && std::abs(y) <= 5;
}

struct Campaign {
  std::string object;
  int form;
  std::string approach = "top";
};

// a campaign over the settings, every trial finished with its known outcome unless finished is
// false
void make_campaign(const fs::path& db_path, const std::string& name,
                   const std::vector<Campaign>& settings, bool finished = true) {
  Database db = Database::open(db_path, Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo info = test::grid_campaign_info(name, kStep);
  std::vector<PlannedTrial> plan;
  for (const Campaign& c : settings) {
    test::TrialGrid grid;
    grid.object = c.object;
    grid.form = c.form;
    grid.approach = c.approach;
    grid.x_mm = grid.y_mm = test::offsets_mm(10.0, kStep);
    grid.repetitions = 2;
    test::append_trials(plan, grid);
  }
  const CampaignInfo stored = store.create_campaign(info, plan);
  if (!finished) return;
  for (const PlannedTrial& t : store.planned_trials(stored.id, true)) {
    StoredResult r;
    const bool ok = succeeds(t.strategy, t.offset_x_mm, t.offset_y_mm, t.repetition);
    r.outcome = ok ? "success" : "failure";
    if (!ok) r.failure_reason = "missed";
    r.contact_times_s = "[null,null,null,null,null]";
    r.grasp_forces_n = "[null,null,null,null,null]";
    store.store_result(t.id, r);
  }
}

// the same map the command draws, to find where each cell lands
render::SuccessMap expected_map(const std::string& object, int form) {
  render::SuccessMap map;
  map.step = kStep * 1e-3;
  for (double x = -10; x <= 10; x += kStep) {
    for (double y = -10; y <= 10; y += kStep) {
      render::MapCell c;
      c.offset = {x * 1e-3, y * 1e-3};
      c.adaptive_attempts = c.non_adaptive_attempts = 2;
      for (int rep = 0; rep < 2; ++rep) {
        c.adaptive_successes += succeeds("adaptive", x, y, rep);
        c.non_adaptive_successes += succeeds("non_adaptive", x, y, rep);
      }
      map.cells.push_back(c);
    }
  }
  const ObjectModel& o = ObjectCatalogue::default_catalogue().get(object);
  render::set_plan_geometry(
      map, plan_grasp(default_hand_model(), form, Approach::kTop, expected_object(o)));
  return map;
}

int over_white(float c, float a) {
  return static_cast<int>(std::lround(255.0 * (c * a + 1 - a)));
}

void expect_cell(const render::Image& image, const render::SuccessMap& map, double x_mm,
                 double y_mm, CellClass k, float opacity) {
  const Eigen::Vector2d p =
      render::map_pixel(map, image.width(), image.height(), {x_mm * 1e-3, y_mm * 1e-3});
  const render::Rgba8 px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
  const render::Color c = render::cell_color(k);
  EXPECT_NEAR(px.r, over_white(c.r, opacity), 2) << x_mm << "," << y_mm;
  EXPECT_NEAR(px.g, over_white(c.g, opacity), 2) << x_mm << "," << y_mm;
  EXPECT_NEAR(px.b, over_white(c.b, opacity), 2) << x_mm << "," << y_mm;
}

TEST(ExportMap, KnownCellsHaveTheirColourAndOpacity) {
  TempDir dir;
  make_campaign(dir / "t.db", "known", {{"glue_stick", 2}});
  const auto r = run_graspctl({"export", "map", "--db", (dir / "t.db").string(), "--campaign",
                               "known", "--out", (dir / "map.png").string(), "--size", "900x900"});
  ASSERT_EQ(r.status, 0) << r.err;
  const render::Image image = render::read_png(dir / "map.png");
  ASSERT_EQ(image.width(), 900);
  const render::SuccessMap map = expected_map("glue_stick", 2);
  // cells away from the object's outline (radius 15 mm) and the arrows along y = 0
  expect_cell(image, map, -5, 5, CellClass::kBoth, 1.0f);
  expect_cell(image, map, 5, -5, CellClass::kBoth, 1.0f);
  expect_cell(image, map, -10, 10, CellClass::kAdaptiveOnly, 1.0f);
  expect_cell(image, map, 10, 10, CellClass::kAdaptiveOnly, 0.5f);
  expect_cell(image, map, -10, -10, CellClass::kNonAdaptiveOnly, 0.5f);
  const Eigen::Vector2d p = render::map_pixel(map, 900, 900, {0.010, -0.010});
  EXPECT_EQ(image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y())),
            (render::Rgba8{255, 255, 255, 255}));
  // the title band holds text
  int dark = 0;
  for (int y = 0; y < 35; ++y) {
    for (int x = 0; x < 900; ++x)
      dark += image.pixel(x, y).r < 128;
  }
  EXPECT_GT(dark, 200);
  EXPECT_NE(r.out.find("map.png"), std::string::npos) << r.out;
}

TEST(ExportMap, SameDatabaseSameBytesAndAPanelOfEveryForm) {
  TempDir dir;
  make_campaign(dir / "t.db", "forms", {{"glue_stick", 3}, {"glue_stick", 2}, {"spray_bottle", 5}});
  const std::string db = (dir / "t.db").string();
  for (const char* out : {"a.png", "b.png"}) {
    const auto r = run_graspctl({"export", "map", "--db", db, "--campaign", "forms", "--form", "2",
                                 "--out", (dir / out).string(), "--size", "400x400"});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(test::read_file(dir / "a.png"), test::read_file(dir / "b.png"));
  const auto r = run_graspctl(
      {"export", "panel", "--db", db, "--campaign", "forms", "--out", (dir / "p.png").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const render::Image panel = render::read_png(dir / "p.png");
  EXPECT_EQ(panel.width(), 1800);
  // every third has green cells
  for (int third = 0; third < 3; ++third) {
    int green = 0;
    for (int y = 0; y < panel.height(); ++y) {
      for (int x = third * 600; x < (third + 1) * 600; ++x) {
        const render::Rgba8 p = panel.pixel(x, y);
        green += p.g > 140 && p.r < 60 && p.b < 80;
      }
    }
    EXPECT_GT(green, 200) << "map " << third;
  }
  // several settings and no filter: the map command asks which one
  const auto many = run_graspctl(
      {"export", "map", "--db", db, "--campaign", "forms", "--out", (dir / "m.png").string()});
  EXPECT_EQ(many.status, 2);
  EXPECT_NE(many.err.find("glue_stick/3/top"), std::string::npos) << many.err;
  EXPECT_FALSE(fs::exists(dir / "m.png"));
}

TEST(ExportMap, BadInputExitsTwoAndLeavesNoFile) {
  TempDir dir;
  make_campaign(dir / "t.db", "known", {{"glue_stick", 2}});
  make_campaign(dir / "t.db", "empty", {{"glue_stick", 2}}, false);
  const std::string db = (dir / "t.db").string();
  const std::string out = (dir / "x.png").string();
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--campaign", "nope", "--out", out}, "nope"},
      {{"--campaign", "known", "--object", "teapot", "--out", out}, "teapot"},
      {{"--campaign", "known", "--form", "5", "--out", out}, "--form 5"},
      {{"--campaign", "known", "--approach", "side", "--out", out}, "side"},
      {{"--campaign", "empty", "--out", out}, "no finished trials"},
      {{"--campaign", "known", "--out", out, "--size", "big"}, "--size"},
      {{"--campaign", "known", "--out", out, "--size", "5x5"}, "5x5"},
      {{"--campaign", "known", "--out", (dir / "no" / "x.png").string()}, "x.png"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"export", "map", "--db", db};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = run_graspctl(args);
    EXPECT_EQ(r.status, 2) << c.says << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  }
  const auto missing_db = run_graspctl(
      {"export", "panel", "--db", (dir / "none.db").string(), "--campaign", "known", "--out", out});
  EXPECT_EQ(missing_db.status, 2) << missing_db.err;
  const auto empty_panel =
      run_graspctl({"export", "panel", "--db", db, "--campaign", "empty", "--out", out});
  EXPECT_EQ(empty_panel.status, 2) << empty_panel.err;
  // nothing but the database in the directory
  for (const auto& entry : fs::recursive_directory_iterator(dir.path())) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.rfind("t.db", 0) == 0) << name;
  }
}

}  // namespace
}  // namespace graspctl
