// graspctl export map|panel|engines through the real binary, on database files with known cell
// outcomes: the colour and opacity at known cell centres, byte-identical files for the same data,
// and bad input refused with exit status 2 and no file left behind. The engines' campaign is
// written here trial by trial, so it needs no MuJoCo in the build.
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
  expect_cell(image, map, 10, -10, CellClass::kNeither, 1.0f);  // grey, not the white of not run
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

// MuJoCo's outcome of a trial of the engines' campaign: ODE's (succeeds), but for the adaptive
// strategy at (5, -5), where it fails, and at (10, -10), where it succeeds
bool mujoco_succeeds(const std::string& strategy, double x, double y, int rep) {
  if (strategy == "adaptive" && x == 5 && y == -5) return false;
  if (strategy == "adaptive" && x == 10 && y == -10) return true;
  return succeeds(strategy, x, y, rep);
}

// the glue stick's 2-finger grasp from the top on ODE and, with the same seeds, on MuJoCo; every
// trial finished with its known outcome
void make_engines_campaign(const fs::path& db_path, const std::string& name,
                           const std::string& placement = "grid") {
  Database db = Database::open(db_path, Database::Mode::kCreate);
  TrialStore store(db);
  CampaignInfo info = test::grid_campaign_info(name, kStep);
  info.placement = placement;
  if (placement != "grid") info.grid_step_mm.reset();
  test::TrialGrid grid;
  grid.x_mm = grid.y_mm = test::offsets_mm(10.0, kStep);
  grid.repetitions = 2;
  std::vector<PlannedTrial> plan = test::grid_trials(grid);
  const std::size_t n = plan.size();
  for (std::size_t i = 0; i < n; ++i) {
    PlannedTrial t = plan[i];
    t.engine = "mujoco";
    t.position = static_cast<int>(n + i);
    plan.push_back(t);
  }
  const CampaignInfo stored = store.create_campaign(info, plan);
  for (const PlannedTrial& t : store.planned_trials(stored.id, true)) {
    const bool ok = t.engine == "ode"
                        ? succeeds(t.strategy, t.offset_x_mm, t.offset_y_mm, t.repetition)
                        : mujoco_succeeds(t.strategy, t.offset_x_mm, t.offset_y_mm, t.repetition);
    store.store_result(t.id, test::finished_result(ok ? "success" : "failure"));
  }
}

// the map export engines draws of the adaptive pairs, to find where each cell lands
render::SuccessMap expected_engines_map() {
  render::SuccessMap map = expected_map("glue_stick", 2);
  map.series = {"ODE", "MuJoCo", "both engines"};
  for (render::MapCell& c : map.cells) {
    const double x = c.offset.x() * 1e3, y = c.offset.y() * 1e3;
    c.adaptive_successes = c.non_adaptive_successes = 0;
    for (int rep = 0; rep < 2; ++rep) {
      c.adaptive_successes += succeeds("adaptive", x, y, rep);
      c.non_adaptive_successes += mujoco_succeeds("adaptive", x, y, rep);
    }
  }
  return map;
}

TEST(ExportEngines, CellsSayWhichEngineSucceeded) {
  TempDir dir;
  make_engines_campaign(dir / "t.db", "twin");
  const std::string db = (dir / "t.db").string();
  const auto r = run_graspctl({"export", "engines", "--db", db, "--campaign", "twin", "--strategy",
                               "adaptive", "--out", (dir / "e.png").string(), "--size", "900x900"});
  ASSERT_EQ(r.status, 0) << r.err;
  // 25 cells, 2 repetitions: 4 pairs disagree, 2 each way
  EXPECT_NE(r.out.find("glue_stick/2/top adaptive, ode vs mujoco on 50 pairs: agree 46 (92.0%)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("only ode 2, only mujoco 2"), std::string::npos) << r.out;
  const render::Image image = render::read_png(dir / "e.png");
  const render::SuccessMap map = expected_engines_map();
  expect_cell(image, map, -5, 5, CellClass::kBoth, 1.0f);
  expect_cell(image, map, 10, 10, CellClass::kBoth, 0.5f);
  expect_cell(image, map, 5, -5, CellClass::kAdaptiveOnly, 1.0f);       // only ODE: red
  expect_cell(image, map, 10, -10, CellClass::kNonAdaptiveOnly, 1.0f);  // only MuJoCo: blue
  // neither engine succeeds: grey, not the white of a cell not run
  expect_cell(image, map, -10, -10, CellClass::kNeither, 1.0f);
  // the same database, the same bytes
  const auto again =
      run_graspctl({"export", "engines", "--db", db, "--campaign", "twin", "--strategy", "adaptive",
                    "--out", (dir / "f.png").string(), "--size", "900x900"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(test::read_file(dir / "e.png"), test::read_file(dir / "f.png"));
  // the non-adaptive pairs agree everywhere
  const auto na = run_graspctl({"export", "engines", "--db", db, "--campaign", "twin", "--strategy",
                                "non-adaptive", "--out", (dir / "n.png").string()});
  ASSERT_EQ(na.status, 0) << na.err;
  EXPECT_NE(na.out.find("non_adaptive, ode vs mujoco on 50 pairs: agree 50 (100.0%)"),
            std::string::npos)
      << na.out;
}

TEST(ExportEngines, MapsOfATwoEngineCampaignChooseTheEngine) {
  TempDir dir;
  make_engines_campaign(dir / "t.db", "twin");
  const std::string db = (dir / "t.db").string();
  const auto both = run_graspctl(
      {"export", "map", "--db", db, "--campaign", "twin", "--out", (dir / "m.png").string()});
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("glue_stick/2/top on mujoco"), std::string::npos) << both.err;
  EXPECT_NE(both.err.find("--engine ode|mujoco"), std::string::npos) << both.err;
  const auto mujoco = run_graspctl({"export", "map", "--db", db, "--campaign", "twin", "--engine",
                                    "mujoco", "--out", (dir / "m.png").string()});
  ASSERT_EQ(mujoco.status, 0) << mujoco.err;
  EXPECT_NE(mujoco.out.find("glue_stick/2/top on mujoco"), std::string::npos) << mujoco.out;
  const auto panel = run_graspctl(
      {"export", "panel", "--db", db, "--campaign", "twin", "--out", (dir / "p.png").string()});
  ASSERT_EQ(panel.status, 0) << panel.err;
  EXPECT_NE(panel.out.find("1 maps"), std::string::npos) << panel.out;
}

TEST(ExportEngines, BadInputExitsTwoAndLeavesNoFile) {
  TempDir dir;
  make_engines_campaign(dir / "t.db", "twin");
  make_engines_campaign(dir / "t.db", "scattered", "random");
  make_campaign(dir / "t.db", "known", {{"glue_stick", 2}});
  const std::string db = (dir / "t.db").string();
  const std::string out = (dir / "x.png").string();
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--campaign", "twin", "--out", out}, "choose one with --strategy"},
      {{"--campaign", "twin", "--strategy", "sideways", "--out", out}, "--strategy sideways"},
      {{"--campaign", "twin", "--object", "mug", "--strategy", "adaptive", "--out", out}, "mug"},
      {{"--campaign", "known", "--strategy", "adaptive", "--out", out}, "one engine"},
      {{"--campaign", "scattered", "--strategy", "adaptive", "--out", out}, "at random"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"export", "engines", "--db", db};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const auto r = run_graspctl(args);
    EXPECT_EQ(r.status, 2) << c.says << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace graspctl
