#pragma once
// Builders of the rows that storage, export and console tests write to a trial database without
// running a trial: a campaign's description, the planned trials of a grid, a finished result, and
// a file written by SQLite alone.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "storage/trial_store.hpp"

namespace graspctl::test {

//! A simulated grid campaign named `name`, revision 1, labelled "label of NAME", an empty plan.
CampaignInfo grid_campaign_info(std::string_view name, double grid_step_mm = 5.0);

//! The trials of one grasp setting over a grid of offsets.
struct TrialGrid {
  std::string object = "glue_stick";
  int form = 2;
  std::string approach = "top";
  std::vector<double> x_mm{0.0};
  std::vector<double> y_mm{0.0};
  std::vector<std::string> strategies{"adaptive", "non_adaptive"};
  int repetitions = 1;
  //! the seed of the first cell's first repetition; the next (cell, repetition) takes the next
  //! seed, and every strategy of one shares it, as in a campaign's plan
  std::int64_t first_seed = 1;
};

//! The offsets from -half_mm to half_mm in steps of step_mm [mm].
std::vector<double> offsets_mm(double half_mm, double step_mm);

//! Appends the grid's trials to plan, in the order x, y, strategy, repetition, their positions
//! following plan's last.
void append_trials(std::vector<PlannedTrial>& plan, const TrialGrid& grid);

//! The grid's trials alone, positions from 0.
std::vector<PlannedTrial> grid_trials(const TrialGrid& grid);

//! The storage tests' small plan: the glue stick, form 2, from the top, x in {-5, 0, 5} mm,
//! y = 0, both strategies, two repetitions, seeds from 1001 (12 trials).
std::vector<PlannedTrial> small_plan();

//! A finished trial's result: outcome "success", "failure" or "error", a failure with the reason
//! given, a success lifted 100 mm; the thumb touched at 0.1 s.
StoredResult finished_result(std::string_view outcome, std::string_view failure_reason = "missed");

//! Writes a database file with SQLite alone, running sql on it, the way an older graspctl (or
//! another program) left it; a gtest failure if SQLite refuses.
void write_raw_database(const std::filesystem::path& path, const std::string& sql);

}  // namespace graspctl::test
