#include "storage/schema.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "storage/database.hpp"

namespace graspctl::schema {
namespace {

// version 1: campaigns (one row per revision of a plan), their planned trials, and one result
// row per finished trial; the primary key of results is the trial, so no trial is stored twice
constexpr std::string_view kVersion1 = R"sql(
CREATE TABLE campaigns (
  id           INTEGER PRIMARY KEY,
  name         TEXT NOT NULL CHECK (length(name) > 0),
  revision     INTEGER NOT NULL CHECK (revision >= 1),
  label        TEXT NOT NULL DEFAULT '',
  description  TEXT NOT NULL DEFAULT '',
  operator     TEXT NOT NULL DEFAULT '',
  backend      TEXT NOT NULL,
  placement    TEXT NOT NULL CHECK (placement IN ('grid', 'random')),
  grid_step_mm REAL CHECK (grid_step_mm IS NULL OR grid_step_mm > 0),
  plan         TEXT NOT NULL,
  created_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (name, revision)
);

CREATE TABLE trials (
  id          INTEGER PRIMARY KEY,
  campaign_id INTEGER NOT NULL REFERENCES campaigns (id) ON DELETE CASCADE,
  position    INTEGER NOT NULL CHECK (position >= 0),
  object      TEXT NOT NULL,
  form        INTEGER NOT NULL CHECK (form IN (2, 3, 5)),
  approach    TEXT NOT NULL CHECK (approach IN ('top', 'side')),
  strategy    TEXT NOT NULL CHECK (strategy IN ('adaptive', 'non_adaptive')),
  offset_x_mm REAL NOT NULL,
  offset_y_mm REAL NOT NULL,
  repetition  INTEGER NOT NULL CHECK (repetition >= 0),
  seed        INTEGER NOT NULL CHECK (seed >= 0),
  UNIQUE (campaign_id, position)
);
CREATE INDEX trials_by_setting ON trials (campaign_id, object, form, approach, strategy);

CREATE TABLE results (
  trial_id                 INTEGER PRIMARY KEY REFERENCES trials (id) ON DELETE CASCADE,
  outcome                  TEXT NOT NULL CHECK (outcome IN ('success', 'failure', 'error')),
  failure_reason           TEXT,
  finished_at              TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  wall_time_s              REAL,
  approach_displacement_mm REAL,
  approach_tilt_deg        REAL,
  first_contact_finger     INTEGER,
  first_contact_time_s     REAL,
  contact_times_s          TEXT,
  grasp_forces_n           TEXT,
  lift_height_mm           REAL,
  hold_slip_mm             REAL,
  final_tilt_deg           REAL,
  simulated_time_s         REAL,
  solver_messages          INTEGER,
  note                     TEXT
);

CREATE VIEW trial_results AS
SELECT c.name AS campaign, c.revision AS revision, c.label AS label, c.operator AS operator,
       c.backend AS backend, t.id AS trial_id, t.position AS position, t.object AS object,
       t.form AS form, t.approach AS approach, t.strategy AS strategy,
       t.offset_x_mm AS offset_x_mm, t.offset_y_mm AS offset_y_mm, t.repetition AS repetition,
       t.seed AS seed, r.outcome AS outcome, r.failure_reason AS failure_reason,
       r.finished_at AS finished_at, r.wall_time_s AS wall_time_s,
       r.approach_displacement_mm AS approach_displacement_mm,
       r.approach_tilt_deg AS approach_tilt_deg, r.first_contact_finger AS first_contact_finger,
       r.first_contact_time_s AS first_contact_time_s, r.contact_times_s AS contact_times_s,
       r.grasp_forces_n AS grasp_forces_n, r.lift_height_mm AS lift_height_mm,
       r.hold_slip_mm AS hold_slip_mm, r.final_tilt_deg AS final_tilt_deg,
       r.simulated_time_s AS simulated_time_s, r.solver_messages AS solver_messages,
       r.note AS note
FROM results r
JOIN trials t ON t.id = r.trial_id
JOIN campaigns c ON c.id = t.campaign_id;
)sql";

// version 2: a result says who judged it (the operator of a real-hand trial; NULL when the
// physics did), and the view shows it; the rows of version 1 keep everything and are NULL there.
// The view is written out again in full on purpose: a migration is the frozen text of one step of
// the schema's history (a version 1 file is taken to version 2 by exactly this), so neither step
// may be built from a piece the other shares, or changing one would silently change the other
constexpr std::string_view kVersion2 = R"sql(
ALTER TABLE results ADD COLUMN judged_by TEXT;

DROP VIEW trial_results;
CREATE VIEW trial_results AS
SELECT c.name AS campaign, c.revision AS revision, c.label AS label, c.operator AS operator,
       c.backend AS backend, t.id AS trial_id, t.position AS position, t.object AS object,
       t.form AS form, t.approach AS approach, t.strategy AS strategy,
       t.offset_x_mm AS offset_x_mm, t.offset_y_mm AS offset_y_mm, t.repetition AS repetition,
       t.seed AS seed, r.outcome AS outcome, r.failure_reason AS failure_reason,
       r.finished_at AS finished_at, r.wall_time_s AS wall_time_s,
       r.approach_displacement_mm AS approach_displacement_mm,
       r.approach_tilt_deg AS approach_tilt_deg, r.first_contact_finger AS first_contact_finger,
       r.first_contact_time_s AS first_contact_time_s, r.contact_times_s AS contact_times_s,
       r.grasp_forces_n AS grasp_forces_n, r.lift_height_mm AS lift_height_mm,
       r.hold_slip_mm AS hold_slip_mm, r.final_tilt_deg AS final_tilt_deg,
       r.simulated_time_s AS simulated_time_s, r.solver_messages AS solver_messages,
       r.note AS note, r.judged_by AS judged_by
FROM results r
JOIN trials t ON t.id = r.trial_id
JOIN campaigns c ON c.id = t.campaign_id;
)sql";

// version 3: a result keeps the object's tilt relative to the palm when the lift began (the
// post-grasp pose by which the trial judges a grasp, with final_tilt_deg), and the view shows it
// beside final_tilt_deg; the rows of versions 1 and 2 keep everything and are NULL there. The view
// is written out in full again, for the reason version 2 gives
constexpr std::string_view kVersion3 = R"sql(
ALTER TABLE results ADD COLUMN grasp_tilt_deg REAL;

DROP VIEW trial_results;
CREATE VIEW trial_results AS
SELECT c.name AS campaign, c.revision AS revision, c.label AS label, c.operator AS operator,
       c.backend AS backend, t.id AS trial_id, t.position AS position, t.object AS object,
       t.form AS form, t.approach AS approach, t.strategy AS strategy,
       t.offset_x_mm AS offset_x_mm, t.offset_y_mm AS offset_y_mm, t.repetition AS repetition,
       t.seed AS seed, r.outcome AS outcome, r.failure_reason AS failure_reason,
       r.finished_at AS finished_at, r.wall_time_s AS wall_time_s,
       r.approach_displacement_mm AS approach_displacement_mm,
       r.approach_tilt_deg AS approach_tilt_deg, r.first_contact_finger AS first_contact_finger,
       r.first_contact_time_s AS first_contact_time_s, r.contact_times_s AS contact_times_s,
       r.grasp_forces_n AS grasp_forces_n, r.lift_height_mm AS lift_height_mm,
       r.hold_slip_mm AS hold_slip_mm, r.grasp_tilt_deg AS grasp_tilt_deg,
       r.final_tilt_deg AS final_tilt_deg, r.simulated_time_s AS simulated_time_s,
       r.solver_messages AS solver_messages, r.note AS note, r.judged_by AS judged_by
FROM results r
JOIN trials t ON t.id = r.trial_id
JOIN campaigns c ON c.id = t.campaign_id;
)sql";

// version 4: a planned trial records the values of the parameters its campaign sweeps, as
// canonical JSON ('{}' when nothing is swept: every trial of versions 1 to 3), and the view shows
// them after the seed. The view is written out in full again, for the reason version 2 gives
constexpr std::string_view kVersion4 = R"sql(
ALTER TABLE trials ADD COLUMN params TEXT NOT NULL DEFAULT '{}';

DROP VIEW trial_results;
CREATE VIEW trial_results AS
SELECT c.name AS campaign, c.revision AS revision, c.label AS label, c.operator AS operator,
       c.backend AS backend, t.id AS trial_id, t.position AS position, t.object AS object,
       t.form AS form, t.approach AS approach, t.strategy AS strategy,
       t.offset_x_mm AS offset_x_mm, t.offset_y_mm AS offset_y_mm, t.repetition AS repetition,
       t.seed AS seed, t.params AS params, r.outcome AS outcome,
       r.failure_reason AS failure_reason, r.finished_at AS finished_at,
       r.wall_time_s AS wall_time_s, r.approach_displacement_mm AS approach_displacement_mm,
       r.approach_tilt_deg AS approach_tilt_deg, r.first_contact_finger AS first_contact_finger,
       r.first_contact_time_s AS first_contact_time_s, r.contact_times_s AS contact_times_s,
       r.grasp_forces_n AS grasp_forces_n, r.lift_height_mm AS lift_height_mm,
       r.hold_slip_mm AS hold_slip_mm, r.grasp_tilt_deg AS grasp_tilt_deg,
       r.final_tilt_deg AS final_tilt_deg, r.simulated_time_s AS simulated_time_s,
       r.solver_messages AS solver_messages, r.note AS note, r.judged_by AS judged_by
FROM results r
JOIN trials t ON t.id = r.trial_id
JOIN campaigns c ON c.id = t.campaign_id;
)sql";

// version 5: who runs a campaign now, and which of its trials each runner has taken. A runner is
// one process (its host, the boot of that host, its process id and the start time that tells it
// from a later process of the same id) with a heartbeat; a claim holds one trial for one runner
// until its result is stored. A runner that was killed leaves its rows behind; the next runner
// proves them stale and deletes them, and the claims go with them (ON DELETE CASCADE). The index
// serves the order in which runners take trials: most fingers first, then plan order
constexpr std::string_view kVersion5 = R"sql(
CREATE TABLE runners (
  id           INTEGER PRIMARY KEY,
  campaign_id  INTEGER NOT NULL REFERENCES campaigns (id) ON DELETE CASCADE,
  host         TEXT NOT NULL,
  boot_id      TEXT NOT NULL,
  pid          INTEGER NOT NULL CHECK (pid > 0),
  start_ticks  INTEGER NOT NULL CHECK (start_ticks >= 0),
  started_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  heartbeat_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX runners_by_campaign ON runners (campaign_id);

CREATE TABLE claims (
  trial_id   INTEGER PRIMARY KEY REFERENCES trials (id) ON DELETE CASCADE,
  runner_id  INTEGER NOT NULL REFERENCES runners (id) ON DELETE CASCADE,
  claimed_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
CREATE INDEX claims_by_runner ON claims (runner_id);
CREATE INDEX trials_by_run_order ON trials (campaign_id, form DESC, position);
)sql";

// version 6: a result keeps the grasp's quality (the Ferrari-Canny epsilon, the wrench space's
// volume and the contact points they came from) and the disturbance test after the hold: its kind
// (the campaign's pull6 or bump, or an operator's manual bump or pull on a real hand), whether
// the grasp passed it, and per pull direction the largest force held; NULL where not measured or
// not run (every row of versions 1 to 5). The view shows them after judged_by, and is written out
// in full again, for the reason version 2 gives
constexpr std::string_view kVersion6 = R"sql(
ALTER TABLE results ADD COLUMN grasp_epsilon REAL;
ALTER TABLE results ADD COLUMN grasp_volume REAL;
ALTER TABLE results ADD COLUMN grasp_contacts INTEGER;
ALTER TABLE results ADD COLUMN disturbance TEXT
  CHECK (disturbance IS NULL OR disturbance IN ('pull6', 'bump', 'manual'));
ALTER TABLE results ADD COLUMN disturbance_passed INTEGER
  CHECK (disturbance_passed IS NULL OR disturbance_passed IN (0, 1));
ALTER TABLE results ADD COLUMN pull_plus_x_n REAL;
ALTER TABLE results ADD COLUMN pull_minus_x_n REAL;
ALTER TABLE results ADD COLUMN pull_plus_y_n REAL;
ALTER TABLE results ADD COLUMN pull_minus_y_n REAL;
ALTER TABLE results ADD COLUMN pull_plus_z_n REAL;
ALTER TABLE results ADD COLUMN pull_minus_z_n REAL;

DROP VIEW trial_results;
CREATE VIEW trial_results AS
SELECT c.name AS campaign, c.revision AS revision, c.label AS label, c.operator AS operator,
       c.backend AS backend, t.id AS trial_id, t.position AS position, t.object AS object,
       t.form AS form, t.approach AS approach, t.strategy AS strategy,
       t.offset_x_mm AS offset_x_mm, t.offset_y_mm AS offset_y_mm, t.repetition AS repetition,
       t.seed AS seed, t.params AS params, r.outcome AS outcome,
       r.failure_reason AS failure_reason, r.finished_at AS finished_at,
       r.wall_time_s AS wall_time_s, r.approach_displacement_mm AS approach_displacement_mm,
       r.approach_tilt_deg AS approach_tilt_deg, r.first_contact_finger AS first_contact_finger,
       r.first_contact_time_s AS first_contact_time_s, r.contact_times_s AS contact_times_s,
       r.grasp_forces_n AS grasp_forces_n, r.lift_height_mm AS lift_height_mm,
       r.hold_slip_mm AS hold_slip_mm, r.grasp_tilt_deg AS grasp_tilt_deg,
       r.final_tilt_deg AS final_tilt_deg, r.simulated_time_s AS simulated_time_s,
       r.solver_messages AS solver_messages, r.note AS note, r.judged_by AS judged_by,
       r.grasp_epsilon AS grasp_epsilon, r.grasp_volume AS grasp_volume,
       r.grasp_contacts AS grasp_contacts, r.disturbance AS disturbance,
       r.disturbance_passed AS disturbance_passed, r.pull_plus_x_n AS pull_plus_x_n,
       r.pull_minus_x_n AS pull_minus_x_n, r.pull_plus_y_n AS pull_plus_y_n,
       r.pull_minus_y_n AS pull_minus_y_n, r.pull_plus_z_n AS pull_plus_z_n,
       r.pull_minus_z_n AS pull_minus_z_n
FROM results r
JOIN trials t ON t.id = r.trial_id
JOIN campaigns c ON c.id = t.campaign_id;
)sql";

// version 7: a planned trial records the physics engine that runs it ('ode' or 'mujoco'), NULL
// for a trial of a real hand (backend 'can:IFACE'), which has none. Every trial of versions 1 to
// 6 that did not run on a real hand ran on ODE, the only engine there was (the emulator's
// simulated hand too), and gets 'ode'. The view shows the engine after the strategy, and is
// written out in full again, for the reason version 2 gives
constexpr std::string_view kVersion7 = R"sql(
ALTER TABLE trials ADD COLUMN engine TEXT
  CHECK (engine IS NULL OR engine IN ('ode', 'mujoco'));
UPDATE trials SET engine = 'ode'
  WHERE campaign_id IN (SELECT id FROM campaigns WHERE backend NOT LIKE 'can:%');

DROP VIEW trial_results;
CREATE VIEW trial_results AS
SELECT c.name AS campaign, c.revision AS revision, c.label AS label, c.operator AS operator,
       c.backend AS backend, t.id AS trial_id, t.position AS position, t.object AS object,
       t.form AS form, t.approach AS approach, t.strategy AS strategy, t.engine AS engine,
       t.offset_x_mm AS offset_x_mm, t.offset_y_mm AS offset_y_mm, t.repetition AS repetition,
       t.seed AS seed, t.params AS params, r.outcome AS outcome,
       r.failure_reason AS failure_reason, r.finished_at AS finished_at,
       r.wall_time_s AS wall_time_s, r.approach_displacement_mm AS approach_displacement_mm,
       r.approach_tilt_deg AS approach_tilt_deg, r.first_contact_finger AS first_contact_finger,
       r.first_contact_time_s AS first_contact_time_s, r.contact_times_s AS contact_times_s,
       r.grasp_forces_n AS grasp_forces_n, r.lift_height_mm AS lift_height_mm,
       r.hold_slip_mm AS hold_slip_mm, r.grasp_tilt_deg AS grasp_tilt_deg,
       r.final_tilt_deg AS final_tilt_deg, r.simulated_time_s AS simulated_time_s,
       r.solver_messages AS solver_messages, r.note AS note, r.judged_by AS judged_by,
       r.grasp_epsilon AS grasp_epsilon, r.grasp_volume AS grasp_volume,
       r.grasp_contacts AS grasp_contacts, r.disturbance AS disturbance,
       r.disturbance_passed AS disturbance_passed, r.pull_plus_x_n AS pull_plus_x_n,
       r.pull_minus_x_n AS pull_minus_x_n, r.pull_plus_y_n AS pull_plus_y_n,
       r.pull_minus_y_n AS pull_minus_y_n, r.pull_plus_z_n AS pull_plus_z_n,
       r.pull_minus_z_n AS pull_minus_z_n
FROM results r
JOIN trials t ON t.id = r.trial_id
JOIN campaigns c ON c.id = t.campaign_id;
)sql";

}  // namespace

std::string_view migration(int to) {
  switch (to) {
    case 1:
      return kVersion1;
    case 2:
      return kVersion2;
    case 3:
      return kVersion3;
    case 4:
      return kVersion4;
    case 5:
      return kVersion5;
    case 6:
      return kVersion6;
    case 7:
      return kVersion7;
    default:
      throw StorageError(fmt::format("no migration to schema version {} exists", to));
  }
}

ColumnType trial_results_column_type(std::string_view column) {
  static constexpr std::string_view kIntegers[] = {"revision",
                                                   "trial_id",
                                                   "position",
                                                   "form",
                                                   "repetition",
                                                   "seed",
                                                   "first_contact_finger",
                                                   "solver_messages",
                                                   "grasp_contacts",
                                                   "disturbance_passed"};
  static constexpr std::string_view kReals[] = {
      "offset_x_mm",       "offset_y_mm",          "wall_time_s",      "approach_displacement_mm",
      "approach_tilt_deg", "first_contact_time_s", "lift_height_mm",   "hold_slip_mm",
      "grasp_tilt_deg",    "final_tilt_deg",       "simulated_time_s", "grasp_epsilon",
      "grasp_volume",      "pull_plus_x_n",        "pull_minus_x_n",   "pull_plus_y_n",
      "pull_minus_y_n",    "pull_plus_z_n",        "pull_minus_z_n"};
  if (std::ranges::find(kIntegers, column) != std::end(kIntegers)) return ColumnType::kInteger;
  if (std::ranges::find(kReals, column) != std::end(kReals)) return ColumnType::kReal;
  return ColumnType::kText;
}

std::vector<std::string_view> trial_results_column_values(std::string_view column) {
  if (column == "outcome") return {"success", "failure", "error"};
  if (column == "strategy") return {"adaptive", "non_adaptive"};
  if (column == "approach") return {"top", "side"};
  if (column == "engine") return {"ode", "mujoco"};
  if (column == "disturbance") return {"pull6", "bump", "manual"};
  return {};
}

}  // namespace graspctl::schema
