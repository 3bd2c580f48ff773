#pragma once
//! The schema of the trial database, as the SQL of each migration step. docs/database.md
//! describes every table, column and the view trial_results.

#include <string_view>
#include <vector>

namespace graspctl::schema {

//! The SQL that takes a database from schema version `to - 1` to version `to` (1 creates it).
std::string_view migration(int to);

//! The columns of the view trial_results, in order.
inline constexpr std::string_view kTrialResultsColumns[] = {
    "campaign",
    "revision",
    "label",
    "operator",
    "backend",
    "trial_id",
    "position",
    "object",
    "form",
    "approach",
    "strategy",
    "engine",
    "offset_x_mm",
    "offset_y_mm",
    "repetition",
    "seed",
    "params",
    "outcome",
    "failure_reason",
    "finished_at",
    "wall_time_s",
    "approach_displacement_mm",
    "approach_tilt_deg",
    "first_contact_finger",
    "first_contact_time_s",
    "contact_times_s",
    "grasp_forces_n",
    "lift_height_mm",
    "hold_slip_mm",
    "grasp_tilt_deg",
    "final_tilt_deg",
    "simulated_time_s",
    "solver_messages",
    "note",
    "judged_by",
    "grasp_epsilon",
    "grasp_volume",
    "grasp_contacts",
    "disturbance",
    "disturbance_passed",
    "pull_plus_x_n",
    "pull_minus_x_n",
    "pull_plus_y_n",
    "pull_minus_y_n",
    "pull_plus_z_n",
    "pull_minus_z_n",
};

//! What a column of trial_results holds.
enum class ColumnType { kInteger, kReal, kText };
//! The type of a column of trial_results (kText for a text column and for a name it lacks).
ColumnType trial_results_column_type(std::string_view column);
//! The values a text column of trial_results may take ("outcome": success, failure, error), or
//! an empty list for a free one.
std::vector<std::string_view> trial_results_column_values(std::string_view column);

}  // namespace graspctl::schema
