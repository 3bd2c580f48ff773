#include "tests/support/trial_builders.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>

namespace graspctl::test {

CampaignInfo grid_campaign_info(std::string_view name, double grid_step_mm) {
  CampaignInfo c;
  c.name = std::string(name);
  c.revision = 1;
  c.label = "label of " + c.name;
  c.backend = "sim";
  c.placement = "grid";
  c.grid_step_mm = grid_step_mm;
  c.plan = "{}";
  return c;
}

std::vector<double> offsets_mm(double half_mm, double step_mm) {
  std::vector<double> out;
  const auto steps = static_cast<int>(std::lround(2.0 * half_mm / step_mm));
  for (int k = 0; k <= steps; ++k)
    out.push_back(-half_mm + k * step_mm);
  return out;
}

void append_trials(std::vector<PlannedTrial>& plan, const TrialGrid& grid) {
  const auto repetitions = static_cast<std::int64_t>(grid.repetitions);
  std::int64_t cell = 0;
  for (double x : grid.x_mm) {
    for (double y : grid.y_mm) {
      for (const std::string& strategy : grid.strategies) {
        for (int rep = 0; rep < grid.repetitions; ++rep) {
          PlannedTrial t;
          t.position = static_cast<int>(plan.size());
          t.object = grid.object;
          t.form = grid.form;
          t.approach = grid.approach;
          t.strategy = strategy;
          t.offset_x_mm = x;
          t.offset_y_mm = y;
          t.repetition = rep;
          t.seed = grid.first_seed + cell * repetitions + rep;
          plan.push_back(t);
        }
      }
      ++cell;
    }
  }
}

std::vector<PlannedTrial> grid_trials(const TrialGrid& grid) {
  std::vector<PlannedTrial> plan;
  append_trials(plan, grid);
  return plan;
}

std::vector<PlannedTrial> small_plan() {
  TrialGrid grid;
  grid.x_mm = {-5.0, 0.0, 5.0};
  grid.repetitions = 2;
  grid.first_seed = 1001;
  return grid_trials(grid);
}

StoredResult finished_result(std::string_view outcome, std::string_view failure_reason) {
  const bool success = outcome == "success";
  StoredResult r;
  r.outcome = std::string(outcome);
  if (!success) r.failure_reason = std::string(failure_reason);
  r.lift_height_mm = success ? 100.0 : 0.0;
  r.contact_times_s = "[0.1,null,null,null,null]";
  return r;
}

void write_raw_database(const std::filesystem::path& path, const std::string& sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, &message);
  const std::string error = message != nullptr ? message : "";
  sqlite3_free(message);
  sqlite3_close(raw);
  ASSERT_EQ(rc, SQLITE_OK) << error;
}

}  // namespace graspctl::test
