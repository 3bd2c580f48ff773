// The database file: opening and refusing files, the schema and its migrations, read-only
// connections, the write-ahead log's files, transactions and bad SQL.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <random>

#include "storage/database.hpp"
#include "storage/schema.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/process.hpp"
#include "tests/support/trial_builders.hpp"

namespace graspctl {
namespace {

using test::TempDir;

TEST(Database, InMemoryGetsTheSchema) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  EXPECT_EQ(db.schema_version(), kSchemaVersion);
  EXPECT_EQ(db.scalar_int("PRAGMA application_id"), kApplicationId);
  EXPECT_EQ(db.scalar_int("PRAGMA foreign_keys"), 1);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM sqlite_schema WHERE name = 'trial_results'"), 1);
}

TEST(Database, FileIsInWalModeWithABusyTimeout) {
  TempDir dir;
  Database db = Database::open(dir / "t.db", Database::Mode::kCreate);
  Statement s = db.prepare("PRAGMA journal_mode");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_text(0), "wal");
  EXPECT_EQ(db.scalar_int("PRAGMA busy_timeout"), kBusyTimeoutMs);
}

TEST(Database, MissingFileIsRefusedAndNotCreated) {
  TempDir dir;
  EXPECT_THROW(Database::open(dir / "none.db", Database::Mode::kReadOnly), StorageError);
  EXPECT_THROW(Database::open(dir / "none.db", Database::Mode::kReadWrite), StorageError);
  EXPECT_FALSE(std::filesystem::exists(dir / "none.db"));
  EXPECT_THROW(Database::open(dir.path(), Database::Mode::kReadOnly), StorageError);
}

TEST(Database, TextFileIsNotADatabaseAndStaysAsItWas) {
  TempDir dir;
  const auto path = dir / "notes.txt";
  std::ofstream(path) << "these are my notes, not a database\n";
  for (auto mode :
       {Database::Mode::kReadOnly, Database::Mode::kReadWrite, Database::Mode::kCreate}) {
    try {
      Database::open(path, mode);
      ADD_FAILURE() << "opened a text file";
    } catch (const StorageError& e) {
      EXPECT_NE(std::string(e.what()).find("not a graspctl database"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(test::read_file(path), "these are my notes, not a database\n");
}

// a database cut short (a copy that did not finish) is named as truncated, not as a foreign file,
// and is left as it was
TEST(Database, TruncatedFileIsNamedAsTruncatedAndLeftAsItWas) {
  TempDir dir;
  const auto path = dir / "cut.db";
  {
    Database db = Database::open(path, Database::Mode::kCreate);
    db.exec(
        "CREATE TABLE pad (x); WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n "
        "WHERE i < 200) INSERT INTO pad SELECT randomblob(1000) FROM n");
  }
  const auto full = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, full / 2);
  for (auto mode : {Database::Mode::kReadOnly, Database::Mode::kReadWrite}) {
    try {
      Database::open(path, mode);
      ADD_FAILURE() << "opened a truncated file";
    } catch (const StorageError& e) {
      EXPECT_NE(std::string(e.what()).find(
                    fmt::format("damaged (truncated: the file has {} bytes", full / 2)),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(std::filesystem::file_size(path), full / 2);
  }
}

// a schema version graspctl never wrote, or one that does not match the file's tables (changed by
// hand), is named as such with the file, and the file is left as it was
TEST(Database, AVersionThatDoesNotMatchTheTablesIsNamedAndLeftAsItWas) {
  TempDir dir;
  const auto path = dir / "t.db";
  { Database::open(path, Database::Mode::kCreate); }
  const auto set_version = [&](int v) {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, fmt::format("PRAGMA user_version = {}", v).c_str(), nullptr,
                           nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  };
  const auto refusal = [&](Database::Mode mode) {
    try {
      Database::open(path, mode);
    } catch (const StorageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ASSERT_NO_FATAL_FAILURE(set_version(-1));
  const std::string before = test::read_file(path);
  for (auto mode : {Database::Mode::kReadOnly, Database::Mode::kReadWrite}) {
    const std::string why = refusal(mode);
    EXPECT_NE(why.find(path.string() + ": schema version -1 is none that graspctl ever wrote"),
              std::string::npos)
        << why;
  }
  EXPECT_EQ(test::read_file(path), before);
  // the newest tables under an older number: the migration meets columns that exist already
  ASSERT_NO_FATAL_FAILURE(set_version(kSchemaVersion - 1));
  const std::string older = test::read_file(path);
  const std::string why = refusal(Database::Mode::kReadWrite);
  EXPECT_NE(
      why.find(fmt::format("its tables do not match its schema version {}", kSchemaVersion - 1)),
      std::string::npos)
      << why;
  EXPECT_EQ(test::read_file(path), older);
}

TEST(Database, ForeignSqliteDatabaseIsRefused) {
  TempDir dir;
  const auto path = dir / "other.db";
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "CREATE TABLE x (a); INSERT INTO x VALUES (1);", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  EXPECT_THROW(Database::open(path, Database::Mode::kCreate), StorageError);
  EXPECT_THROW(Database::open(path, Database::Mode::kReadOnly), StorageError);
}

TEST(Database, NewerSchemaIsRefused) {
  TempDir dir;
  const auto path = dir / "new.db";
  {
    Database db = Database::open(path, Database::Mode::kCreate);
    db.exec(fmt::format("PRAGMA user_version = {}", kSchemaVersion + 1));
  }
  try {
    Database::open(path, Database::Mode::kReadWrite);
    ADD_FAILURE() << "opened a newer schema";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Database::open(path, Database::Mode::kReadOnly), StorageError);
}

// a database file as a graspctl of schema version 1 wrote it: two trials, one finished with a
// note, one not
void write_version1_file(const std::filesystem::path& path) {
  const std::string sql = std::string(schema::migration(1)) + fmt::format(R"sql(
PRAGMA application_id = {};
PRAGMA user_version = 1;
INSERT INTO campaigns (id, name, revision, operator, backend, placement, grid_step_mm, plan)
  VALUES (1, 'old', 1, 'ana', 'sim', 'grid', 5.0, '{{}}');
INSERT INTO trials VALUES (1, 1, 0, 'glue_stick', 2, 'top', 'adaptive', 5.0, 0.0, 0, 11);
INSERT INTO trials VALUES (2, 1, 1, 'glue_stick', 2, 'top', 'non_adaptive', 5.0, 0.0, 0, 11);
INSERT INTO results (trial_id, outcome, failure_reason, lift_height_mm, note)
  VALUES (1, 'failure', 'tipped', 0.5, 'an old note');
)sql",
                                                                          kApplicationId);
  test::write_raw_database(path, sql);
}

TEST(Database, Version1FileMigratesAndKeepsItsRows) {
  TempDir dir;
  const auto path = dir / "v1.db";
  write_version1_file(path);
  // a reader does not migrate: it asks for a writer first
  EXPECT_THROW(Database::open(path, Database::Mode::kReadOnly), StorageError);
  {
    Database db = Database::open(path, Database::Mode::kReadWrite);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    TrialStore store(db);
    // the old rows are all there, the new columns are NULL on them
    const auto trials = store.trials_of_cell(1, {"glue_stick", 2, "top"}, 5.0, 0.0);
    ASSERT_EQ(trials.size(), 2u);
    ASSERT_TRUE(trials[0].result.has_value());
    EXPECT_EQ(trials[0].result->outcome, "failure");
    EXPECT_EQ(trials[0].result->failure_reason, "tipped");
    EXPECT_EQ(trials[0].result->note, "an old note");
    EXPECT_EQ(trials[0].result->lift_height_mm, 0.5);
    EXPECT_TRUE(trials[0].result->judged_by.empty());
    EXPECT_TRUE(std::isnan(trials[0].result->grasp_tilt_deg));
    EXPECT_FALSE(trials[0].finished_at.empty());
    EXPECT_FALSE(trials[1].result.has_value());
    EXPECT_EQ(store.progress(1).done, 1);
    // the unfinished trial takes a judged result
    StoredResult judged = test::finished_result("success");
    judged.note = "held";
    judged.judged_by = "bea";
    EXPECT_TRUE(store.store_result(2, judged));
  }
  Database db = Database::open(path, Database::Mode::kReadOnly);
  TrialStore store(db);
  const QueryResult q = store.query("old", {});
  EXPECT_EQ(q.columns, trial_results_columns());
  const auto judged = static_cast<std::size_t>(
      std::find(q.columns.begin(), q.columns.end(), "judged_by") - q.columns.begin());
  ASSERT_LT(judged, q.columns.size());
  ASSERT_EQ(q.rows.size(), 2u);
  EXPECT_EQ(q.rows[0][judged], SqlValue(nullptr));
  EXPECT_EQ(q.rows[1][judged], SqlValue(std::string("bea")));
  EXPECT_EQ(q.rows[0][3], SqlValue(std::string("ana")));  // the campaign's operator
  const auto kept = store.trials_of_cell(1, {"glue_stick", 2, "top"}, 5.0, 0.0);
  EXPECT_EQ(kept[1].result->judged_by, "bea");
  EXPECT_EQ(kept[1].result->note, "held");
}

// a database file as a graspctl of schema version 2 wrote it: a simulated trial with all its
// metrics, a judged real-hand trial, and a trial not finished
void write_version2_file(const std::filesystem::path& path) {
  const std::string sql = std::string(schema::migration(1)) + std::string(schema::migration(2)) +
                          fmt::format(R"sql(
PRAGMA application_id = {};
PRAGMA user_version = 2;
INSERT INTO campaigns (id, name, revision, operator, backend, placement, grid_step_mm, plan)
  VALUES (1, 'sim', 1, 'ana', 'sim', 'grid', 10.0, '{{}}'),
         (2, 'hand', 1, 'ana', 'emulator', 'grid', 10.0, '{{}}');
INSERT INTO trials VALUES (1, 1, 0, 'glue_stick', 2, 'top', 'non_adaptive', 30.0, 0.0, 0, 7);
INSERT INTO trials VALUES (2, 1, 1, 'glue_stick', 2, 'top', 'adaptive', 30.0, 0.0, 0, 7);
INSERT INTO trials VALUES (3, 2, 0, 'glue_stick', 2, 'top', 'adaptive', 0.0, 0.0, 0, 5);
INSERT INTO results (trial_id, outcome, failure_reason, finished_at, wall_time_s,
                     approach_displacement_mm, approach_tilt_deg, first_contact_finger,
                     first_contact_time_s, contact_times_s, grasp_forces_n, lift_height_mm,
                     hold_slip_mm, final_tilt_deg, simulated_time_s, solver_messages)
  VALUES (1, 'failure', 'tilted', '2026-01-02T03:04:05.678Z', 0.75, 12.5, 3.25, 1, 0.42,
          '[0.45,0.42,null,null,null]', '[1.5,1.25,null,null,null]', 99.5, 0.25, 21.5, 3.5, 2);
INSERT INTO results (trial_id, outcome, note, judged_by, first_contact_finger)
  VALUES (3, 'success', 'held', 'bea', 0);
)sql",
                                      kApplicationId);
  test::write_raw_database(path, sql);
}

// the rows of a query on a file of any version, read without graspctl's checks or migration
QueryResult raw_rows(const std::filesystem::path& path, const char* sql) {
  QueryResult out;
  sqlite3* raw = nullptr;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK &&
      sqlite3_prepare_v2(raw, sql, -1, &s, nullptr) == SQLITE_OK) {
    for (int i = 0; i < sqlite3_column_count(s); ++i)
      out.columns.emplace_back(sqlite3_column_name(s, i));
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::vector<SqlValue>& row = out.rows.emplace_back();
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        switch (sqlite3_column_type(s, i)) {
          case SQLITE_NULL:
            row.emplace_back(nullptr);
            break;
          case SQLITE_INTEGER:
            row.emplace_back(static_cast<std::int64_t>(sqlite3_column_int64(s, i)));
            break;
          case SQLITE_FLOAT:
            row.emplace_back(sqlite3_column_double(s, i));
            break;
          default:
            row.emplace_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, i))));
        }
      }
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(raw);
  return out;
}

// a query's rows without one of its columns, which must be there and hold value in every row
QueryResult without_column(QueryResult q, const std::string& column, const SqlValue& value) {
  const auto it = std::find(q.columns.begin(), q.columns.end(), column);
  EXPECT_NE(it, q.columns.end()) << column;
  if (it == q.columns.end()) return q;
  const auto k = it - q.columns.begin();
  q.columns.erase(it);
  for (std::vector<SqlValue>& row : q.rows) {
    EXPECT_EQ(row[static_cast<std::size_t>(k)], value) << column;
    row.erase(row.begin() + k);
  }
  return q;
}

// the same for a column that must be NULL in every row
QueryResult without_null_column(QueryResult q, const std::string& column) {
  return without_column(std::move(q), column, SqlValue(nullptr));
}

// the same for the columns that version 6 added to results and the view
QueryResult without_version6_columns(QueryResult q) {
  for (const char* column : {"grasp_epsilon", "grasp_volume", "grasp_contacts", "disturbance",
                             "disturbance_passed", "pull_plus_x_n", "pull_minus_x_n",
                             "pull_plus_y_n", "pull_minus_y_n", "pull_plus_z_n", "pull_minus_z_n"})
    q = without_null_column(std::move(q), column);
  return q;
}

// what a trial of a campaign without a sweep keeps in trials.params (version 4 on)
const SqlValue kNothingSwept = std::string("{}");
// what a simulated trial of versions 1 to 6 keeps in trials.engine (version 7 on): it ran on ODE
const SqlValue kOde = std::string("ode");

// the same for the engine, which version 7 added to trials and the view: every old row ran on ODE
QueryResult without_engine(QueryResult q) {
  return without_column(std::move(q), "engine", kOde);
}

TEST(Database, Version2FileMigratesAndKeepsEveryRow) {
  TempDir dir;
  const auto path = dir / "v2.db";
  write_version2_file(path);
  constexpr const char* kTables[] = {
      "SELECT * FROM campaigns ORDER BY id", "SELECT * FROM trials ORDER BY id",
      "SELECT * FROM results ORDER BY trial_id", "SELECT * FROM trial_results ORDER BY trial_id"};
  std::vector<QueryResult> before;
  for (const char* sql : kTables)
    before.push_back(raw_rows(path, sql));
  ASSERT_EQ(before[2].rows.size(), 2u);
  ASSERT_EQ(before[3].rows.size(), 2u);
  // a reader does not migrate: it asks for a writer first, and leaves the file at version 2
  EXPECT_THROW(Database::open(path, Database::Mode::kReadOnly), StorageError);
  EXPECT_EQ(std::get<std::int64_t>(raw_rows(path, "PRAGMA user_version").rows.at(0).at(0)), 2);
  {
    Database db = Database::open(path, Database::Mode::kReadWrite);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
  }
  // campaigns are as they were; trials have their swept values, none, and their engine, ODE;
  // results and the view have the new columns, NULL (or nothing swept, or ODE) on every old row,
  // and everything else as it was
  EXPECT_EQ(raw_rows(path, kTables[0]).rows, before[0].rows);
  const QueryResult trials =
      without_engine(without_column(raw_rows(path, kTables[1]), "params", kNothingSwept));
  EXPECT_EQ(trials.columns, before[1].columns);
  EXPECT_EQ(trials.rows, before[1].rows);
  const QueryResult results = raw_rows(path, kTables[2]);
  const QueryResult after_results =
      without_version6_columns(without_null_column(results, "grasp_tilt_deg"));
  EXPECT_EQ(after_results.columns, before[2].columns);
  EXPECT_EQ(after_results.rows, before[2].rows);
  const QueryResult view = raw_rows(path, kTables[3]);
  const QueryResult after_view = without_engine(without_version6_columns(
      without_column(without_null_column(view, "grasp_tilt_deg"), "params", kNothingSwept)));
  EXPECT_EQ(after_view.columns, before[3].columns);
  EXPECT_EQ(after_view.rows, before[3].rows);
  // the view's columns are the documented ones, the tilt when grasped beside the final tilt
  EXPECT_EQ(view.columns, trial_results_columns());
  const auto grasp = std::find(view.columns.begin(), view.columns.end(), "grasp_tilt_deg");
  ASSERT_NE(grasp, view.columns.end());
  EXPECT_EQ(*(grasp + 1), "final_tilt_deg");

  // the migrated file takes a version 3 result and reads its rows back
  {
    Database db = Database::open(path, Database::Mode::kReadWrite);
    TrialStore store(db);
    StoredResult r = test::finished_result("success");
    r.grasp_tilt_deg = 4.5;
    r.final_tilt_deg = 2.25;
    EXPECT_TRUE(store.store_result(2, r));
    const auto cell = store.trials_of_cell(1, {"glue_stick", 2, "top"}, 30.0, 0.0);
    ASSERT_EQ(cell.size(), 2u);
    ASSERT_TRUE(cell[0].result && cell[1].result);
    EXPECT_EQ(cell[0].result->failure_reason, "tilted");
    EXPECT_DOUBLE_EQ(cell[0].result->final_tilt_deg, 21.5);
    EXPECT_TRUE(std::isnan(cell[0].result->grasp_tilt_deg));
    EXPECT_EQ(cell[0].finished_at, "2026-01-02T03:04:05.678Z");
    EXPECT_DOUBLE_EQ(cell[1].result->grasp_tilt_deg, 4.5);
    EXPECT_DOUBLE_EQ(cell[1].result->final_tilt_deg, 2.25);
  }
  Database ro = Database::open(path, Database::Mode::kReadOnly);
  const QueryResult q = TrialStore(ro).query(std::nullopt, {});
  ASSERT_EQ(q.rows.size(), 3u);
  EXPECT_EQ(q.columns, trial_results_columns());
}

// a database file as a graspctl of schema version 3 wrote it: a campaign of two trials, one
// finished with every metric
void write_version3_file(const std::filesystem::path& path) {
  const std::string sql = std::string(schema::migration(1)) + std::string(schema::migration(2)) +
                          std::string(schema::migration(3)) +
                          fmt::format(R"sql(
PRAGMA application_id = {};
PRAGMA user_version = 3;
INSERT INTO campaigns (id, name, revision, operator, backend, placement, grid_step_mm, plan)
  VALUES (1, 'three', 1, 'ana', 'sim', 'grid', 10.0, '{{}}');
INSERT INTO trials VALUES (1, 1, 0, 'glue_stick', 2, 'top', 'adaptive', 10.0, 0.0, 0, 3);
INSERT INTO trials VALUES (2, 1, 1, 'glue_stick', 2, 'top', 'non_adaptive', 10.0, 0.0, 0, 3);
INSERT INTO results (trial_id, outcome, failure_reason, finished_at, wall_time_s,
                     approach_displacement_mm, approach_tilt_deg, first_contact_finger,
                     first_contact_time_s, contact_times_s, grasp_forces_n, lift_height_mm,
                     hold_slip_mm, grasp_tilt_deg, final_tilt_deg, simulated_time_s,
                     solver_messages)
  VALUES (1, 'success', NULL, '2026-02-03T04:05:06.789Z', 0.5, 0.25, 0.5, 0, 0.7,
          '[0.7,0.72,null,null,null]', '[2.5,2.25,null,null,null]', 98.5, 0.5, 1.5, 2.5, 4.25, 0);
)sql",
                                      kApplicationId);
  test::write_raw_database(path, sql);
}

TEST(Database, Version3FileMigratesAndItsTrialsSweepNothing) {
  TempDir dir;
  const auto path = dir / "v3.db";
  write_version3_file(path);
  const QueryResult trials_before = raw_rows(path, "SELECT * FROM trials ORDER BY id");
  const QueryResult view_before = raw_rows(path, "SELECT * FROM trial_results ORDER BY trial_id");
  ASSERT_EQ(view_before.rows.size(), 1u);
  // a reader asks for a writer first and leaves the file at version 3
  EXPECT_THROW(Database::open(path, Database::Mode::kReadOnly), StorageError);
  EXPECT_EQ(std::get<std::int64_t>(raw_rows(path, "PRAGMA user_version").rows.at(0).at(0)), 3);
  {
    Database db = Database::open(path, Database::Mode::kReadWrite);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    // the old trials are one setting that sweeps nothing, and keep working
    TrialStore store(db);
    const auto settings = store.settings(1);
    ASSERT_EQ(settings.size(), 1u);
    EXPECT_EQ(settings[0], (GraspSetting{"glue_stick", 2, "top", "{}"}));
    EXPECT_TRUE(store.swept_values(1).empty());
    EXPECT_EQ(store.planned_trials(1, true).at(0).params, "{}");
    EXPECT_TRUE(store.store_result(2, test::finished_result("failure")));
    EXPECT_EQ(store.pairs(1).size(), 1u);
  }
  // every old row is as it was, with nothing swept in the new column, just after the seed
  const QueryResult trials = without_engine(
      without_column(raw_rows(path, "SELECT * FROM trials ORDER BY id"), "params", kNothingSwept));
  EXPECT_EQ(trials.columns, trials_before.columns);
  EXPECT_EQ(trials.rows, trials_before.rows);
  const QueryResult view = raw_rows(path, "SELECT * FROM trial_results ORDER BY trial_id");
  EXPECT_EQ(view.columns, trial_results_columns());
  const auto seed = std::find(view.columns.begin(), view.columns.end(), "seed");
  ASSERT_NE(seed, view.columns.end());
  EXPECT_EQ(*(seed + 1), "params");
  ASSERT_EQ(view.rows.size(), 2u);
  QueryResult first =
      without_engine(without_version6_columns(without_column(view, "params", kNothingSwept)));
  first.rows.resize(1);
  EXPECT_EQ(first.rows, view_before.rows);
}

// a database file as a graspctl of schema version 5 wrote it: a campaign of two trials, one
// finished
void write_version5_file(const std::filesystem::path& path) {
  std::string sql;
  for (int v = 1; v <= 5; ++v)
    sql += std::string(schema::migration(v));
  sql += fmt::format(R"sql(
PRAGMA application_id = {};
PRAGMA user_version = 5;
INSERT INTO campaigns (id, name, revision, operator, backend, placement, grid_step_mm, plan)
  VALUES (1, 'five', 1, 'ana', 'sim', 'grid', 10.0, '{{}}');
INSERT INTO trials VALUES (1, 1, 0, 'glue_stick', 2, 'top', 'adaptive', 10.0, 0.0, 0, 3, '{{}}');
INSERT INTO trials VALUES (2, 1, 1, 'glue_stick', 2, 'top', 'non_adaptive', 10.0, 0.0, 0, 3,
                           '{{}}');
INSERT INTO results (trial_id, outcome, finished_at, lift_height_mm, grasp_tilt_deg)
  VALUES (1, 'success', '2026-03-04T05:06:07.890Z', 99.0, 1.5);
)sql",
                     kApplicationId);
  test::write_raw_database(path, sql);
}

// Version 6 adds the grasp's quality and the disturbance test: NULL on every old row, shown in
// the view after judged_by, and a new result keeps every one of them, NULL where not measured.
TEST(Database, Version5FileGetsTheQualityColumnsAndKeepsItsRows) {
  TempDir dir;
  const auto path = dir / "v5.db";
  write_version5_file(path);
  const QueryResult view_before = raw_rows(path, "SELECT * FROM trial_results ORDER BY trial_id");
  ASSERT_EQ(view_before.rows.size(), 1u);
  {
    Database db = Database::open(path, Database::Mode::kReadWrite);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    StoredResult r = test::finished_result("success");
    r.grasp_epsilon = 0.0125;
    r.grasp_volume = 2.5e-6;
    r.grasp_contacts = 3;
    r.disturbance = "pull6";
    r.disturbance_passed = false;
    r.pull_held_n = {3.5, 1.25, 3.5, 3.5, 3.5, StoredResult::kNoPull};
    EXPECT_TRUE(TrialStore(db).store_result(2, r));
    // a value outside what the column holds is refused by the database itself
    EXPECT_THROW(db.exec("UPDATE results SET disturbance = 'shake' WHERE trial_id = 1"),
                 StorageError);
    EXPECT_THROW(db.exec("UPDATE results SET disturbance_passed = 2 WHERE trial_id = 1"),
                 StorageError);
  }
  const QueryResult view = raw_rows(path, "SELECT * FROM trial_results ORDER BY trial_id");
  EXPECT_EQ(view.columns, trial_results_columns());
  const auto judged = std::find(view.columns.begin(), view.columns.end(), "judged_by");
  ASSERT_NE(judged, view.columns.end());
  EXPECT_EQ(*(judged + 1), "grasp_epsilon");
  QueryResult old = view;
  old.rows.resize(1);
  old = without_engine(without_version6_columns(old));
  EXPECT_EQ(old.columns, view_before.columns);
  EXPECT_EQ(old.rows, view_before.rows);

  Database ro = Database::open(path, Database::Mode::kReadOnly);
  const auto cell = TrialStore(ro).trials_of_cell(1, {"glue_stick", 2, "top"}, 10.0, 0.0);
  ASSERT_EQ(cell.size(), 2u);
  ASSERT_TRUE(cell[0].result && cell[1].result);
  EXPECT_TRUE(std::isnan(cell[0].result->grasp_epsilon));
  EXPECT_FALSE(cell[0].result->grasp_contacts.has_value());
  EXPECT_TRUE(cell[0].result->disturbance.empty());
  EXPECT_FALSE(cell[0].result->disturbance_passed.has_value());
  const StoredResult& r = *cell[1].result;
  EXPECT_DOUBLE_EQ(r.grasp_epsilon, 0.0125);
  EXPECT_DOUBLE_EQ(r.grasp_volume, 2.5e-6);
  EXPECT_EQ(r.grasp_contacts, 3);
  EXPECT_EQ(r.disturbance, "pull6");
  EXPECT_EQ(r.disturbance_passed, false);
  EXPECT_DOUBLE_EQ(r.pull_held_n[1], 1.25);
  EXPECT_TRUE(std::isnan(r.pull_held_n[5]));
}

// a database file as a graspctl of schema version 6 wrote it: a simulated campaign (two trials,
// one finished with its quality), an emulator's (one trial, finished) and a real hand's (two
// trials, one judged)
void write_version6_file(const std::filesystem::path& path) {
  std::string sql;
  for (int v = 1; v <= 6; ++v)
    sql += std::string(schema::migration(v));
  sql += fmt::format(R"sql(
PRAGMA application_id = {};
PRAGMA user_version = 6;
INSERT INTO campaigns (id, name, revision, operator, backend, placement, grid_step_mm, plan)
  VALUES (1, 'six', 1, 'ana', 'sim', 'grid', 10.0, '{{}}'),
         (2, 'bench', 1, 'ana', 'emulator', 'grid', 10.0, '{{}}'),
         (3, 'hand', 1, 'ana', 'can:can0', 'grid', 10.0, '{{}}');
INSERT INTO trials VALUES (1, 1, 0, 'glue_stick', 2, 'top', 'adaptive', 10.0, 0.0, 0, 3, '{{}}');
INSERT INTO trials VALUES (2, 1, 1, 'glue_stick', 2, 'top', 'non_adaptive', 10.0, 0.0, 0, 3,
                           '{{}}');
INSERT INTO trials VALUES (3, 2, 0, 'glue_stick', 2, 'top', 'adaptive', 0.0, 0.0, 0, 4, '{{}}');
INSERT INTO trials VALUES (4, 3, 0, 'glue_stick', 2, 'top', 'adaptive', 0.0, 0.0, 0, 5, '{{}}');
INSERT INTO trials VALUES (5, 3, 1, 'glue_stick', 2, 'top', 'non_adaptive', 0.0, 0.0, 0, 5,
                           '{{}}');
INSERT INTO results (trial_id, outcome, finished_at, lift_height_mm, grasp_epsilon,
                     grasp_contacts, disturbance, disturbance_passed)
  VALUES (1, 'success', '2026-04-05T06:07:08.901Z', 99.0, 0.02, 3, 'pull6', 1);
INSERT INTO results (trial_id, outcome, failure_reason, finished_at)
  VALUES (3, 'failure', 'missed', '2026-04-05T06:08:00.000Z');
INSERT INTO results (trial_id, outcome, finished_at, note, judged_by, disturbance)
  VALUES (4, 'success', '2026-04-05T06:09:00.000Z', 'held', 'bea', 'manual');
)sql",
                     kApplicationId);
  test::write_raw_database(path, sql);
}

// a query's rows without one of its columns, which must be there, and that column's values
std::pair<QueryResult, std::vector<SqlValue>> split_column(QueryResult q,
                                                           const std::string& column) {
  std::vector<SqlValue> values;
  const auto it = std::find(q.columns.begin(), q.columns.end(), column);
  EXPECT_NE(it, q.columns.end()) << column;
  if (it == q.columns.end()) return {q, values};
  const auto k = it - q.columns.begin();
  q.columns.erase(it);
  for (std::vector<SqlValue>& row : q.rows) {
    values.push_back(row[static_cast<std::size_t>(k)]);
    row.erase(row.begin() + k);
  }
  return {q, values};
}

// Version 7 adds the trial's engine: 'ode' on every old trial that did not run on a real hand
// (the emulator's too), NULL on a real hand's, shown in the view after the strategy; every other
// value of every row is as it was, and the column takes no other engine.
TEST(Database, Version6FileGetsTheEngineOdeButARealHandNone) {
  TempDir dir;
  const auto path = dir / "v6.db";
  write_version6_file(path);
  constexpr const char* kTables[] = {
      "SELECT * FROM campaigns ORDER BY id", "SELECT * FROM trials ORDER BY id",
      "SELECT * FROM results ORDER BY trial_id", "SELECT * FROM trial_results ORDER BY trial_id"};
  std::vector<QueryResult> before;
  for (const char* sql : kTables)
    before.push_back(raw_rows(path, sql));
  ASSERT_EQ(before[1].rows.size(), 5u);
  ASSERT_EQ(before[3].rows.size(), 3u);
  // a reader asks for a writer first and leaves the file at version 6
  EXPECT_THROW(Database::open(path, Database::Mode::kReadOnly), StorageError);
  EXPECT_EQ(std::get<std::int64_t>(raw_rows(path, "PRAGMA user_version").rows.at(0).at(0)), 6);
  {
    Database db = Database::open(path, Database::Mode::kReadWrite);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
  }
  EXPECT_EQ(std::get<std::int64_t>(raw_rows(path, "PRAGMA user_version").rows.at(0).at(0)), 7);
  const SqlValue none = nullptr;
  EXPECT_EQ(raw_rows(path, kTables[0]).rows, before[0].rows);
  EXPECT_EQ(raw_rows(path, kTables[2]).rows, before[2].rows);
  const auto [trials, trial_engines] = split_column(raw_rows(path, kTables[1]), "engine");
  EXPECT_EQ(trials.columns, before[1].columns);
  EXPECT_EQ(trials.rows, before[1].rows);
  EXPECT_EQ(trial_engines, (std::vector<SqlValue>{kOde, kOde, kOde, none, none}));
  const QueryResult view = raw_rows(path, kTables[3]);
  EXPECT_EQ(view.columns, trial_results_columns());
  const auto strategy = std::find(view.columns.begin(), view.columns.end(), "strategy");
  ASSERT_NE(strategy, view.columns.end());
  EXPECT_EQ(*(strategy + 1), "engine");
  const auto [old_view, view_engines] = split_column(view, "engine");
  EXPECT_EQ(old_view.columns, before[3].columns);
  EXPECT_EQ(old_view.rows, before[3].rows);
  EXPECT_EQ(view_engines, (std::vector<SqlValue>{kOde, kOde, none}));

  Database db = Database::open(path, Database::Mode::kReadWrite);
  // the column holds an engine's name or nothing, whoever writes it
  for (const char* bad : {"UPDATE trials SET engine = 'bullet' WHERE id = 1",
                          "UPDATE trials SET engine = 'ODE' WHERE id = 1",
                          "UPDATE trials SET engine = '' WHERE id = 4",
                          "INSERT INTO trials (campaign_id, position, object, form, approach, "
                          "strategy, offset_x_mm, offset_y_mm, repetition, seed, engine) VALUES "
                          "(1, 9, 'glue_stick', 2, 'top', 'adaptive', 0, 0, 0, 1, 'physx')"})
    EXPECT_THROW(db.exec(bad), StorageError) << bad;
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM trials WHERE engine = 'ode'"), 3);
  // the real hand's trials are one setting without an engine, and read and pair as before
  TrialStore store(db);
  const GraspSetting hand{"glue_stick", 2, "top", "{}", ""};
  EXPECT_EQ(store.settings(3), std::vector<GraspSetting>{hand});
  EXPECT_EQ(store.settings(1), (std::vector<GraspSetting>{{"glue_stick", 2, "top", "{}", "ode"}}));
  EXPECT_EQ(store.planned_trial(4).engine, "");
  EXPECT_EQ(store.planned_trial(3).engine, "ode");
  EXPECT_EQ(store.trials_of_cell(3, hand, 0.0, 0.0).size(), 2u);
  EXPECT_TRUE(store.trials_of_cell(3, {"glue_stick", 2, "top"}, 0.0, 0.0).empty());
  StoredResult judged = test::finished_result("failure", "slipped");
  judged.judged_by = "bea";
  EXPECT_TRUE(store.store_result(5, judged));
  ASSERT_EQ(store.pairs(3).size(), 1u);
  EXPECT_EQ(store.pairs(3)[0].setting, hand);
  const auto tallies = store.tallies(3);
  ASSERT_EQ(tallies.size(), 2u);
  EXPECT_EQ(tallies[0].first, hand);
  EXPECT_EQ(tallies[1].second.failures, 1);
  ASSERT_EQ(store.success_map(3, hand).size(), 1u);
  EXPECT_EQ(store.quality_records(3).at(0).setting, hand);
  EXPECT_EQ(store.query(std::nullopt, {{"engine", "ode"}}).rows.size(), 2u);
  EXPECT_TRUE(store.query(std::nullopt, {{"engine", "mujoco"}}).rows.empty());
}

TEST(Database, ReadOnlyConnectionCannotWrite) {
  TempDir dir;
  const auto path = dir / "t.db";
  {
    Database db = Database::open(path, Database::Mode::kCreate);
    TrialStore(db).create_campaign(test::grid_campaign_info("a"), test::small_plan());
  }
  Database ro = Database::open(path, Database::Mode::kReadOnly);
  EXPECT_TRUE(ro.read_only());
  EXPECT_THROW(ro.exec("DELETE FROM trials"), StorageError);
  EXPECT_THROW(ro.exec("PRAGMA user_version = 7"), StorageError);
  EXPECT_THROW(ro.exec("CREATE TABLE x (a)"), StorageError);
  // the reader is a read-write connection under query_only, which stays on
  EXPECT_EQ(ro.scalar_int("PRAGMA query_only"), 1);
  EXPECT_THROW(ro.exec("PRAGMA query_only = 0"), StorageError);
  EXPECT_THROW(ro.exec("PRAGMA main.query_only = false"), StorageError);
  EXPECT_THROW(run_readonly_sql(ro, "PRAGMA query_only = 0"), StorageError);
  EXPECT_EQ(ro.scalar_int("PRAGMA query_only"), 1);
  EXPECT_THROW(ro.exec("DELETE FROM trials"), StorageError);
  // nor can it attach (and so create) another file
  EXPECT_THROW(ro.exec(fmt::format("ATTACH '{}' AS other", (dir / "other.db").string())),
               StorageError);
  EXPECT_FALSE(std::filesystem::exists(dir / "other.db"));
  EXPECT_EQ(ro.scalar_int("SELECT count(*) FROM trials"), 12);
  EXPECT_EQ(ro.schema_version(), kSchemaVersion);
}

bool has_wal_files(const std::filesystem::path& db) {
  return std::filesystem::exists(db.string() + "-wal") ||
         std::filesystem::exists(db.string() + "-shm");
}

TEST(Database, ClosingAStoreLeavesNoWalOrShmFile) {
  TempDir dir;
  const auto path = dir / "t.db";
  {
    Database db = Database::open(path, Database::Mode::kCreate);
    TrialStore store(db);
    const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), test::small_plan());
    for (const PlannedTrial& t : store.planned_trials(c.id, true))
      ASSERT_TRUE(store.store_result(
          t.id, test::finished_result(t.position % 3 != 0 ? "success" : "failure")));
    // while it is open the log is there, and holds what was written
    EXPECT_TRUE(std::filesystem::exists(path.string() + "-wal"));
    EXPECT_TRUE(std::filesystem::exists(path.string() + "-shm"));
  }
  EXPECT_FALSE(has_wal_files(path));
  // every result is in the file itself
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(raw, "SELECT count(*) FROM results", -1, &s, nullptr), SQLITE_OK);
    ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int(s, 0), 12);
    sqlite3_finalize(s);
    sqlite3_close(raw);
  }
  // (that SQLITE_OPEN_READONLY connection closed last, so it left the log behind)
  EXPECT_TRUE(has_wal_files(path));
  // the store's reader does not, also when it finds them there
  {
    Database ro = Database::open(path, Database::Mode::kReadOnly);
    EXPECT_EQ(TrialStore(ro).progress(1).done, 12);
  }
  EXPECT_FALSE(has_wal_files(path));
  {
    Database rw = Database::open(path, Database::Mode::kReadWrite);
    EXPECT_EQ(TrialStore(rw).progress(1).done, 12);
  }
  EXPECT_FALSE(has_wal_files(path));
}

TEST(Database, WhicheverConnectionClosesLastRemovesTheWal) {
  TempDir dir;
  const auto path = dir / "t.db";
  { Database::open(path, Database::Mode::kCreate); }
  std::mt19937 rng(17);
  for (int round = 0; round < 20; ++round) {
    // a writer and two readers, opened and closed in a random order
    std::vector<Database> open;
    open.push_back(Database::open(path, Database::Mode::kReadWrite));
    TrialStore(open.back())
        .create_campaign(test::grid_campaign_info("c" + std::to_string(round)), {});
    open.push_back(Database::open(path, Database::Mode::kReadOnly));
    open.push_back(Database::open(path, Database::Mode::kReadOnly));
    std::shuffle(open.begin(), open.end(), rng);
    for (Database& d : open)
      EXPECT_EQ(d.scalar_int("SELECT count(*) FROM campaigns"), round + 1);
    while (!open.empty()) {
      EXPECT_TRUE(has_wal_files(path)) << "round " << round << ": " << open.size() << " open";
      open.pop_back();
    }
    EXPECT_FALSE(has_wal_files(path)) << "round " << round;
  }
}

std::vector<std::string>& close_reports() {
  static std::vector<std::string> lines;
  return lines;
}

TEST(Database, AStatementThatOutlivesItsConnectionIsReported) {
  TempDir dir;
  const auto path = dir / "t.db";
  close_reports().clear();
  const CloseReport before =
      set_close_report([](const char* line) { close_reports().emplace_back(line); });
  {
    std::optional<Database> db = Database::open(path, Database::Mode::kCreate);
    db->exec("CREATE TABLE kept (a)");
    { Statement done = db->prepare("SELECT 1"); }
    Statement left = db->prepare("SELECT count(*) FROM kept");
    ASSERT_TRUE(left.step());
    db.reset();
    ASSERT_EQ(close_reports().size(), 2u);
    EXPECT_NE(close_reports()[0].find("cannot close the connection"), std::string::npos)
        << close_reports()[0];
    EXPECT_NE(close_reports()[0].find(path.string()), std::string::npos) << close_reports()[0];
    EXPECT_NE(close_reports()[1].find("statement still open: SELECT count(*) FROM kept"),
              std::string::npos)
        << close_reports()[1];
    // a zombie until its last statement goes: the log is still there
    EXPECT_TRUE(has_wal_files(path));
  }
  // then SQLite closes it, checkpoints and removes the log
  EXPECT_FALSE(has_wal_files(path));
  // a connection closed in order says nothing
  { Database::open(path, Database::Mode::kReadWrite).prepare("SELECT 1").step(); }
  EXPECT_EQ(close_reports().size(), 2u);
  set_close_report(before);
}

TEST(Database, TransactionRollsBackUnlessCommitted) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  store.create_campaign(test::grid_campaign_info("a"), test::small_plan());
  {
    Transaction tx(db);
    db.exec("DELETE FROM trials");
  }
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM trials"), 12);
  {
    Transaction tx(db);
    db.exec("DELETE FROM trials WHERE position = 0");
    tx.commit();
  }
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM trials"), 11);
}

TEST(Database, BadSqlAndBadValuesThrow) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  EXPECT_THROW(db.prepare("SELEKT 1"), StorageError);
  EXPECT_THROW(db.prepare("   "), StorageError);
  EXPECT_THROW(db.exec("INSERT INTO trials (campaign_id) VALUES (99)"), StorageError);
  TrialStore store(db);
  auto plan = test::small_plan();
  plan[0].form = 4;  // refused by the CHECK constraint, and the whole campaign with it
  EXPECT_THROW(store.create_campaign(test::grid_campaign_info("bad"), plan), StorageError);
  EXPECT_FALSE(store.find_campaign("bad"));
}

}  // namespace
}  // namespace graspctl
