#pragma once
//! The trial database's records and the operations on them: campaigns and their revisions, the
//! planned trials, one result per finished trial, and the read API that the console, the
//! summaries, the queries, the exports and the success maps use. Values are in the database's
//! units (mm, degrees, s, N), as docs/database.md lists them; storage knows nothing of the
//! simulation, the trials layer converts.

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "storage/database.hpp"

namespace graspctl {

//! One revision of a campaign (a row of campaigns).
struct CampaignInfo {
  std::int64_t id = 0;
  std::string name;
  int revision = 1;
  std::string label;
  std::string description;
  std::string operator_name;
  std::string backend;                 //!< "sim", "emulator" or "can:IFACE"
  std::string placement;               //!< "grid" or "random"
  std::optional<double> grid_step_mm;  //!< cell size of a grid campaign [mm]
  std::string plan;                    //!< the plan as canonical JSON
  std::string created_at;              //!< ISO 8601, UTC
};

//! How long the finished trials of one form on one engine took, over every campaign of a database
//! (for an estimate of how long a plan takes).
struct TrialPace {
  int form = 2;
  std::string engine;        //!< "ode" or "mujoco"; empty for a real hand's trials
  double mean_wall_s = 0.0;  //!< mean wall time of one trial on its worker [s]
  int trials = 0;            //!< finished trials the mean is taken over
};

//! One planned trial (a row of trials).
struct PlannedTrial {
  std::int64_t id = 0;  //!< 0 until stored
  int position = 0;     //!< its place in the plan's order
  std::string object;
  int form = 2;
  std::string approach;  //!< "top" or "side"
  std::string strategy;  //!< "adaptive" or "non_adaptive"
  double offset_x_mm = 0.0;
  double offset_y_mm = 0.0;
  int repetition = 0;
  std::int64_t seed = 0;  //!< 0 .. 2^63-1
  //! the values of the parameters its campaign sweeps, as canonical JSON (encode_params); "{}"
  //! when the campaign sweeps nothing
  std::string params = "{}";
  //! the physics engine of a simulated trial, "ode" or "mujoco"; empty (stored as NULL) for a
  //! trial of a real hand's campaign (backend "can:IFACE"), which has none
  std::string engine = "ode";
};

//! The result of one finished trial (a row of results). NaN numbers are stored as NULL.
struct StoredResult {
  std::string outcome;         //!< "success", "failure" or "error"
  std::string failure_reason;  //!< empty on success (stored as NULL)
  double wall_time_s = 0.0;
  double approach_displacement_mm = 0.0;
  double approach_tilt_deg = 0.0;
  std::optional<int> first_contact_finger;
  double first_contact_time_s = 0.0;
  std::string contact_times_s;  //!< JSON array per finger [s], null where not seen
  std::string grasp_forces_n;   //!< JSON array per finger [N], null where not in contact
  double lift_height_mm = 0.0;
  double hold_slip_mm = 0.0;
  //! the object's tilt relative to the palm when the lift began, against its pose when the
  //! closing began [deg]; NaN (NULL) when the lift never began and on a real hand
  double grasp_tilt_deg = 0.0;
  double final_tilt_deg = 0.0;
  double simulated_time_s = 0.0;
  int solver_messages = 0;
  std::string note;  //!< the operator's note (real-hand trials), empty otherwise
  //! who judged the outcome: the operator of a real-hand trial; empty when the physics did
  std::string judged_by;
  //! the grasp's quality at the end of the hold (docs/quality.md): the Ferrari-Canny epsilon
  //! and the wrench space's volume [-], NaN (NULL) where not measured (a real hand, an error),
  //! and the contact points they came from
  double grasp_epsilon = std::numeric_limits<double>::quiet_NaN();
  double grasp_volume = std::numeric_limits<double>::quiet_NaN();
  std::optional<int> grasp_contacts;
  //! the disturbance test after the hold: "pull6", "bump", "manual" (an operator's bump or pull
  //! on a real hand) or empty (none asked; NULL)
  std::string disturbance;
  //! whether the grasp passed it; nullopt where the test has no result (a failed grasp)
  std::optional<bool> disturbance_passed;
  //! pull6: per direction +x, -x, +y, -y, +z, -z the largest force held [N]; NaN where not run
  std::array<double, 6> pull_held_n{kNoPull, kNoPull, kNoPull, kNoPull, kNoPull, kNoPull};
  static constexpr double kNoPull = std::numeric_limits<double>::quiet_NaN();
};

//! Counts of one strategy in one campaign, or in one cell.
struct StrategyTally {
  std::string strategy;
  int planned = 0;
  int successes = 0;
  int failures = 0;
  int errors = 0;
  int done() const noexcept { return successes + failures + errors; }
  //! Grasp attempts: trials that ended in success or failure (errors are not attempts).
  int attempts() const noexcept { return successes + failures; }
};

//! A campaign with its progress and results so far.
struct CampaignProgress {
  CampaignInfo campaign;
  int planned = 0;
  int done = 0;
  std::vector<StrategyTally> strategies;  //!< in the order adaptive, non_adaptive
};

//! One setting of a campaign: an object, a form and an approach, the values of the swept
//! parameters (a campaign's [sweep] makes one setting per combination of values) and the physics
//! engine (a campaign that runs both makes one setting per engine).
struct GraspSetting {
  std::string object;
  int form = 2;
  std::string approach;
  std::string params = "{}";   //!< the swept values as canonical JSON; "{}": nothing swept
  std::string engine = "ode";  //!< "ode" or "mujoco"; empty for a real hand's trials
  friend bool operator==(const GraspSetting&, const GraspSetting&) = default;
};

//! Two finished trials of one campaign that differ only in their engine: the same setting but
//! for the engine, strategy, offset, repetition and seed, one run by ODE, the other by MuJoCo.
struct EnginePair {
  GraspSetting setting;  //!< with engine "ode"
  std::string strategy;
  double offset_x_mm = 0.0;
  double offset_y_mm = 0.0;
  int repetition = 0;
  std::int64_t seed = 0;
  std::int64_t ode_trial_id = 0;
  std::int64_t mujoco_trial_id = 0;
  bool ode_success = false;
  bool mujoco_success = false;
  std::string ode_reason;  //!< the failure_reason; empty on success
  std::string mujoco_reason;
};

//! What a finished trial (not an error) says of its grasp's quality and its disturbance test.
struct QualityRecord {
  GraspSetting setting;
  std::string strategy;
  double offset_x_mm = 0.0;
  double offset_y_mm = 0.0;
  int repetition = 0;
  bool success = false;
  double grasp_epsilon = std::numeric_limits<double>::quiet_NaN();  //!< NaN: not measured
  std::string disturbance;                 //!< "pull6", "bump", "manual" or empty
  std::optional<bool> disturbance_passed;  //!< nullopt: no result
  std::array<double, 6> pull_held_n{};     //!< NaN where not run
};

//! One cell of a success map: a setting at one offset, with the tallies of both strategies.
struct MapCell {
  GraspSetting setting;
  double offset_x_mm = 0.0;
  double offset_y_mm = 0.0;
  double step_mm = 0.0;  //!< cell edge length (the campaign's grid step) [mm]
  StrategyTally adaptive{"adaptive"};
  StrategyTally non_adaptive{"non_adaptive"};
};

//! A planned trial with its result, if it has finished.
struct TrialRecord {
  PlannedTrial trial;
  std::optional<StoredResult> result;
  std::string finished_at;  //!< empty while unfinished
};

//! A column = value condition on trial_results.
struct ColumnFilter {
  std::string column;
  std::string value;
};

//! A condition on a trial's swept values: the parameter called name has this value.
struct ParamFilter {
  std::string name;
  double value = 0.0;
};

//! Rows of a query with their column names.
struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<SqlValue>> rows;
};

//! The operations on a trial database. Holds a reference to the connection; one TrialStore per
//! connection and thread.
class TrialStore {
 public:
  explicit TrialStore(Database& db) : db_(db) {}

  // ---- campaigns
  //! The latest revision of the campaign called name (or that revision), if it exists.
  std::optional<CampaignInfo> find_campaign(std::string_view name,
                                            std::optional<int> revision = {}) const;
  //! Like find_campaign, but throws StorageError naming the campaigns that do exist.
  CampaignInfo require_campaign(std::string_view name, std::optional<int> revision = {}) const;
  //! Stores a new campaign revision and its planned trials in one transaction; returns it with
  //! its id and creation time. Throws StorageError if that name and revision exist already, or
  //! if a trial's engine does not fit the backend (a real hand's trials have none, every other
  //! trial "ode" or "mujoco"), storing nothing. When stop turns true while the trials are
  //! stored, the transaction is rolled back and StoppedError thrown: nothing is stored.
  CampaignInfo create_campaign(const CampaignInfo& info, const std::vector<PlannedTrial>& trials,
                               const std::atomic<bool>* stop = nullptr);
  //! Every campaign revision with its progress, by name and revision.
  std::vector<CampaignProgress> list_campaigns() const;
  //! The pace of the finished trials, per form and engine (a real hand's: engine empty).
  std::vector<TrialPace> trial_paces() const;
  CampaignProgress progress(std::int64_t campaign_id) const;

  // ---- trials
  //! The planned trials of a campaign in plan order; only the unfinished ones if pending_only.
  std::vector<PlannedTrial> planned_trials(std::int64_t campaign_id, bool pending_only) const;
  //! Stores the result of one trial in its own BEGIN IMMEDIATE transaction. Returns false (and
  //! changes nothing) if that trial already has a result; throws StorageError if there is no such
  //! trial.
  bool store_result(std::int64_t trial_id, const StoredResult& result);
  //! The same inside a write transaction the caller holds (a Transaction on this connection).
  bool insert_result(std::int64_t trial_id, const StoredResult& result);
  //! The planned trial with this id; throws StorageError if there is none.
  PlannedTrial planned_trial(std::int64_t trial_id) const;
  //! The trials of one cell of a campaign (both strategies), with their results.
  std::vector<TrialRecord> trials_of_cell(std::int64_t campaign_id, const GraspSetting& setting,
                                          double offset_x_mm, double offset_y_mm) const;

  // ---- read API for summaries and maps
  //! The settings of a campaign in plan order.
  std::vector<GraspSetting> settings(std::int64_t campaign_id) const;
  //! Per setting and offset, the tallies of both strategies (a grid campaign's success map; a
  //! random one gives one cell per placement, with step_mm 0).
  std::vector<MapCell> success_map(std::int64_t campaign_id,
                                   const std::optional<GraspSetting>& only = {}) const;
  //! The quality and disturbance records of a campaign's finished trials that are not errors,
  //! in plan order (a real-hand trial's quality is NaN).
  std::vector<QualityRecord> quality_records(std::int64_t campaign_id) const;
  //! Every swept parameter of a campaign with the values its trials take, by name, each value
  //! once, in plan order; empty when the campaign sweeps nothing.
  std::vector<std::pair<std::string, std::vector<double>>> swept_values(
      std::int64_t campaign_id) const;
  //! Per setting and strategy, the tallies.
  std::vector<std::pair<GraspSetting, StrategyTally>> tallies(std::int64_t campaign_id) const;
  //! The paired outcomes: for every finished pair of trials that differ only in strategy (same
  //! setting, engine included, offset and repetition), both outcomes.
  struct Pair {
    GraspSetting setting;
    bool adaptive_success = false;
    bool non_adaptive_success = false;
  };
  std::vector<Pair> pairs(std::int64_t campaign_id) const;
  //! The engine cross-check: every pair of finished trials that differ only in the engine (one
  //! "ode", one "mujoco"; equal in every other planned column but the position), in the plan
  //! order of the ODE trial. A pair with an error on either side is left out, and counted by
  //! engine_pair_errors.
  std::vector<EnginePair> engine_pairs(std::int64_t campaign_id) const;
  //! The finished pairs of engine_pairs' kind that it leaves out: an error on either side.
  int engine_pair_errors(std::int64_t campaign_id) const;
  //! Who judged the campaign's finished trials (real-hand trials), with how many each, by name;
  //! empty when the physics judged them all.
  std::vector<std::pair<std::string, int>> judges(std::int64_t campaign_id) const;

  // ---- queries
  //! Rows of trial_results, for one campaign (its latest revision) or all, filtered by
  //! column = value conditions on any column and by swept values (params_match); throws
  //! StorageError for an unknown column.
  QueryResult query(const std::optional<std::string>& campaign,
                    const std::vector<ColumnFilter>& filters,
                    const std::vector<ParamFilter>& params = {}) const;

 private:
  Database& db_;
};

//! Runs one SQL statement that must only read (sqlite3_stmt_readonly); anything else is refused
//! with StorageError before it runs. Use a Database opened in kReadOnly mode for user SQL.
QueryResult run_readonly_sql(const Database& db, std::string_view sql);

//! The columns of the view trial_results.
std::vector<std::string> trial_results_columns();

//! Swept values as the params column keeps them: a JSON object by name, keys sorted, numbers in
//! their shortest exact form; "{}" for none. Equal values give equal text.
std::string encode_params(const std::vector<std::pair<std::string, double>>& values);
//! The values of a params column, by name in sorted order; throws StorageError for text that is
//! not a JSON object of numbers.
std::vector<std::pair<std::string, double>> decode_params(std::string_view json);
//! For people: "controller.closing_speed=0.05, object.friction=0.3"; empty for "{}".
std::string params_label(std::string_view json);
//! Whether the swept values of json have every filter's name with that value.
bool params_match(std::string_view json, const std::vector<ParamFilter>& filters);

}  // namespace graspctl
