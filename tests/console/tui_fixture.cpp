#include "tests/console/tui_fixture.hpp"

#include <fmt/format.h>

#include <cmath>

#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/trial_builders.hpp"

namespace graspctl::test {

bool fixture_adaptive_succeeds(double x_mm, double y_mm) {
  return !(std::abs(x_mm) > 7.5 && std::abs(y_mm) > 7.5);
}

bool fixture_non_adaptive_succeeds(double x_mm, double y_mm) {
  return std::abs(x_mm) < 7.5 && std::abs(y_mm) < 7.5;
}

namespace {

CampaignInfo info(const std::string& name, const std::string& label) {
  CampaignInfo c;
  c.name = name;
  c.label = label;
  c.description = "console test fixture";
  c.operator_name = "tester";
  c.backend = "sim";
  c.placement = "grid";
  c.grid_step_mm = kFixtureStepMm;
  c.plan = "{\"fixture\":\"" + name + "\"}";
  return c;
}

StoredResult result(bool success) {
  StoredResult r;
  r.outcome = success ? "success" : "failure";
  r.failure_reason = success ? "" : "slid_out";
  r.wall_time_s = 0.1;
  r.contact_times_s = "[]";
  r.grasp_forces_n = "[]";
  r.simulated_time_s = 3.0;
  // a grasp held has some quality; a lost one has nothing left to measure
  r.grasp_epsilon = success ? 0.025 : 0.0;
  r.grasp_contacts = success ? 2 : 0;
  return r;
}

}  // namespace

void write_fixture_db(const std::filesystem::path& path) {
  Database db = Database::open(path, Database::Mode::kCreate);
  TrialStore store(db);

  test::TrialGrid grid;
  grid.x_mm = grid.y_mm = test::offsets_mm(kFixtureHalfRangeMm, kFixtureStepMm);
  grid.first_seed = 1000;
  const std::vector<PlannedTrial> plan = test::grid_trials(grid);
  const CampaignInfo fig5 =
      store.create_campaign(info("fig5-mini", "glue stick from the top"), plan);
  for (const PlannedTrial& t : store.planned_trials(fig5.id, true)) {
    const bool ok = t.strategy == "adaptive"
                        ? fixture_adaptive_succeeds(t.offset_x_mm, t.offset_y_mm)
                        : fixture_non_adaptive_succeeds(t.offset_x_mm, t.offset_y_mm);
    store.store_result(t.id, result(ok));
  }

  std::vector<PlannedTrial> side;
  int position = 0;
  for (int rep = 0; rep < 4; ++rep) {
    for (double x = -kFixtureHalfRangeMm; x <= kFixtureHalfRangeMm + 1e-9; x += kFixtureStepMm) {
      PlannedTrial t;
      t.position = position++;
      t.object = "glue_stick";
      t.form = 2;
      t.approach = "side";
      t.strategy = "adaptive";
      t.offset_x_mm = x;
      t.repetition = rep;
      t.seed = 5000 + position;
      side.push_back(t);
    }
  }
  const CampaignInfo s = store.create_campaign(info("side-mini", "side grasp"), side);
  int n = 0;
  for (const PlannedTrial& t : store.planned_trials(s.id, true)) {
    if (n++ >= 8) break;
    store.store_result(t.id, result(false));
  }
}

std::string campaign_file_text(const GlueStickCampaign& c) {
  return fmt::format(R"(name = "{}"
label = "{}"
backend = "{}"
seed = {}
repetitions = {}
strategies = {}

[[grasps]]
object = "glue_stick"
forms = [2]
approaches = ["top"]

[grid]
x_mm = [{}, {}]
y_mm = [{}, {}]
step_mm = {}
)",
                     c.name, c.label, c.backend, c.seed, c.repetitions, c.strategies, c.x_min_mm,
                     c.x_max_mm, c.y_min_mm, c.y_max_mm, c.step_mm);
}

}  // namespace graspctl::test
