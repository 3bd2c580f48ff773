// The trial store: campaigns and their revisions, swept settings, results stored once, the read
// API, and readers working while a writer writes.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <random>
#include <thread>

#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/process.hpp"
#include "tests/support/trial_builders.hpp"

namespace graspctl {
namespace {

using test::TempDir;

CampaignInfo revision(CampaignInfo c, int revision) {
  c.revision = revision;
  return c;
}

// a plan of test::small_plan()'s trials at two values of a swept parameter
std::vector<PlannedTrial> swept_plan() {
  std::vector<PlannedTrial> out;
  int position = 0;
  for (double friction : {0.3, 0.8}) {
    for (PlannedTrial t : test::small_plan()) {
      t.position = position++;
      t.params = encode_params({{"physics.table_friction", friction}});
      out.push_back(t);
    }
  }
  return out;
}

TEST(TrialStore, SweptValuesMakeSettingsOfTheirOwn) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), swept_plan());
  // at 0.3 everything succeeds; at 0.8 the non-adaptive trials fail
  for (const PlannedTrial& t : store.planned_trials(c.id, true)) {
    const bool high = decode_params(t.params).at(0).second == 0.8;
    store.store_result(
        t.id, test::finished_result(!high || t.strategy != "non_adaptive" ? "success" : "failure"));
  }
  const std::string low = R"({"physics.table_friction":0.3})";
  const std::string high = R"({"physics.table_friction":0.8})";
  EXPECT_EQ(store.settings(c.id), (std::vector<GraspSetting>{{"glue_stick", 2, "top", low},
                                                             {"glue_stick", 2, "top", high}}));
  const auto swept = store.swept_values(c.id);
  ASSERT_EQ(swept.size(), 1u);
  EXPECT_EQ(swept[0].first, "physics.table_friction");
  EXPECT_EQ(swept[0].second, (std::vector<double>{0.3, 0.8}));

  const auto tallies = store.tallies(c.id);
  ASSERT_EQ(tallies.size(), 4u);
  EXPECT_EQ(tallies[0].first.params, low);
  EXPECT_EQ(tallies[1].second.successes, 6);
  EXPECT_EQ(tallies[3].first.params, high);
  EXPECT_EQ(tallies[3].second.strategy, "non_adaptive");
  EXPECT_EQ(tallies[3].second.failures, 6);

  // pairs only within one value: 3 offsets x 2 repetitions at each
  const auto pairs = store.pairs(c.id);
  ASSERT_EQ(pairs.size(), 12u);
  for (const auto& p : pairs)
    EXPECT_EQ(p.non_adaptive_success, p.setting.params == low);

  const auto map = store.success_map(c.id, GraspSetting{"glue_stick", 2, "top", high});
  ASSERT_EQ(map.size(), 3u);
  for (const MapCell& cell : map) {
    EXPECT_EQ(cell.setting.params, high);
    EXPECT_EQ(cell.adaptive.successes, 2);
    EXPECT_EQ(cell.non_adaptive.successes, 0);
  }
  EXPECT_EQ(store.success_map(c.id).size(), 6u);
  EXPECT_TRUE(store.success_map(c.id, GraspSetting{"glue_stick", 2, "top"}).empty());
  EXPECT_EQ(store.trials_of_cell(c.id, {"glue_stick", 2, "top", low}, 0.0, 0.0).size(), 4u);

  // rows of one value, compared as numbers
  const QueryResult rows = store.query("a", {}, {{"physics.table_friction", 0.8}});
  ASSERT_EQ(rows.rows.size(), 12u);
  const auto k = static_cast<std::size_t>(
      std::find(rows.columns.begin(), rows.columns.end(), "params") - rows.columns.begin());
  for (const auto& row : rows.rows)
    EXPECT_EQ(row.at(k), SqlValue(high));
  EXPECT_TRUE(store.query("a", {}, {{"physics.table_friction", 0.5}}).rows.empty());
  EXPECT_TRUE(store.query("a", {}, {{"object.mass", 0.3}}).rows.empty());
  EXPECT_EQ(
      store.query("a", {{"strategy", "adaptive"}}, {{"physics.table_friction", 0.3}}).rows.size(),
      6u);
}

TEST(TrialStore, SweptValuesAreCanonicalJson) {
  EXPECT_EQ(encode_params({}), "{}");
  const std::string two =
      encode_params({{"physics.table_friction", 0.3}, {"controller.squeeze", 0.01}});
  EXPECT_EQ(two, R"({"controller.squeeze":0.01,"physics.table_friction":0.3})");  // keys sorted
  EXPECT_EQ(encode_params({{"controller.squeeze", 0.01}, {"physics.table_friction", 0.3}}), two);
  const auto back = decode_params(two);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0], (std::pair<std::string, double>{"controller.squeeze", 0.01}));
  EXPECT_EQ(back[1].second, 0.3);
  EXPECT_EQ(params_label(two), "controller.squeeze=0.01, physics.table_friction=0.3");
  EXPECT_EQ(params_label("{}"), "");
  EXPECT_TRUE(params_match(two, {{"physics.table_friction", 0.3}}));
  EXPECT_TRUE(params_match(two, {}));
  EXPECT_FALSE(params_match(two, {{"physics.table_friction", 0.30000000000000004}}));
  EXPECT_FALSE(params_match("{}", {{"physics.table_friction", 0.3}}));
  for (const char* bad : {"", "[1]", "{\"a\":\"x\"}", "{\"a\":"})
    EXPECT_THROW(decode_params(bad), StorageError) << bad;
}

TEST(TrialStore, TheTiltWhenGraspedRoundTripsAndNaNIsNull) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), test::small_plan());
  const auto pending = store.planned_trials(c.id, true);
  ASSERT_GE(pending.size(), 4u);
  // pending[0] and [1] are adaptive at x = -5, [2] and [3] non-adaptive there
  StoredResult tilted = test::finished_result("failure");
  tilted.failure_reason = "tilted";
  tilted.grasp_tilt_deg = 17.125;
  tilted.final_tilt_deg = 3.5;
  StoredResult not_lifted = test::finished_result("failure");
  not_lifted.grasp_tilt_deg = std::nan("");
  not_lifted.final_tilt_deg = 1.0;
  ASSERT_TRUE(store.store_result(pending[0].id, tilted));
  ASSERT_TRUE(store.store_result(pending[1].id, not_lifted));
  Statement s = db.prepare(
      "SELECT grasp_tilt_deg, final_tilt_deg FROM trial_results ORDER BY position LIMIT 2");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_value(0), SqlValue(17.125));
  EXPECT_EQ(s.column_value(1), SqlValue(3.5));
  ASSERT_TRUE(s.step());
  EXPECT_TRUE(s.is_null(0));
  EXPECT_EQ(s.column_value(1), SqlValue(1.0));
  // and back through the read API
  const auto cell = store.trials_of_cell(c.id, {"glue_stick", 2, "top"}, -5.0, 0.0);
  ASSERT_EQ(cell.size(), 4u);
  ASSERT_TRUE(cell[0].result && cell[1].result);
  EXPECT_EQ(cell[0].result->grasp_tilt_deg, 17.125);
  EXPECT_EQ(cell[0].result->final_tilt_deg, 3.5);
  EXPECT_TRUE(std::isnan(cell[1].result->grasp_tilt_deg));
  EXPECT_FALSE(cell[0].finished_at.empty());
  EXPECT_EQ(store.query("a", {{"grasp_tilt_deg", "17.125"}}).rows.size(), 1u);
}

TEST(TrialStore, CampaignsAndRevisions) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo a1 = store.create_campaign(test::grid_campaign_info("a"), test::small_plan());
  EXPECT_GT(a1.id, 0);
  EXPECT_FALSE(a1.created_at.empty());
  EXPECT_THROW(store.create_campaign(test::grid_campaign_info("a"), test::small_plan()),
               StorageError);
  const CampaignInfo a2 =
      store.create_campaign(revision(test::grid_campaign_info("a"), 2), test::small_plan());
  EXPECT_EQ(store.find_campaign("a")->revision, 2);
  EXPECT_EQ(store.find_campaign("a", 1)->id, a1.id);
  EXPECT_FALSE(store.find_campaign("b"));
  try {
    store.require_campaign("b");
    ADD_FAILURE();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("campaigns stored: a"), std::string::npos) << e.what();
  }
  EXPECT_EQ(store.list_campaigns().size(), 2u);
  EXPECT_EQ(store.planned_trials(a2.id, false).size(), 12u);
}

TEST(TrialStore, EachTrialIsStoredOnce) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), test::small_plan());
  auto pending = store.planned_trials(c.id, true);
  ASSERT_EQ(pending.size(), 12u);
  EXPECT_TRUE(store.store_result(pending[0].id, test::finished_result("success")));
  EXPECT_FALSE(store.store_result(pending[0].id, test::finished_result("failure")));
  EXPECT_THROW(store.store_result(987654, test::finished_result("success")), StorageError);
  EXPECT_THROW(store.store_result(pending[1].id, test::finished_result("maybe")), StorageError);
  EXPECT_EQ(store.planned_trials(c.id, true).size(), 11u);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM results"), 1);
  Statement s = db.prepare(
      "SELECT outcome, failure_reason, lift_height_mm, note, judged_by, grasp_forces_n, "
      "contact_times_s FROM trial_results");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.column_text(0), "success");  // the first result stands
  EXPECT_DOUBLE_EQ(s.column_double(2), 100.0);
  // an empty optional text is stored as NULL, a given one as it is
  EXPECT_TRUE(s.is_null(1));
  EXPECT_TRUE(s.is_null(3));
  EXPECT_TRUE(s.is_null(4));
  EXPECT_TRUE(s.is_null(5));
  EXPECT_EQ(s.column_text(6), "[0.1,null,null,null,null]");
}

TEST(TrialStore, ProgressMapsPairsAndCells) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), test::small_plan());
  // adaptive succeeds everywhere; non-adaptive only at x = 0; one non-adaptive trial errs
  for (const PlannedTrial& t : store.planned_trials(c.id, true)) {
    std::string outcome = "success";
    if (t.strategy == "non_adaptive" && t.offset_x_mm != 0.0) outcome = "failure";
    if (t.strategy == "non_adaptive" && t.offset_x_mm == 5.0 && t.repetition == 1)
      outcome = "error";
    store.store_result(t.id, test::finished_result(outcome));
  }
  const CampaignProgress p = store.progress(c.id);
  EXPECT_EQ(p.planned, 12);
  EXPECT_EQ(p.done, 12);
  ASSERT_EQ(p.strategies.size(), 2u);
  EXPECT_EQ(p.strategies[0].strategy, "adaptive");
  EXPECT_EQ(p.strategies[0].successes, 6);
  EXPECT_EQ(p.strategies[1].successes, 2);
  EXPECT_EQ(p.strategies[1].failures, 3);
  EXPECT_EQ(p.strategies[1].errors, 1);
  EXPECT_EQ(p.strategies[1].attempts(), 5);

  const auto map = store.success_map(c.id);
  ASSERT_EQ(map.size(), 3u);
  EXPECT_DOUBLE_EQ(map[0].offset_x_mm, -5.0);
  EXPECT_DOUBLE_EQ(map[0].step_mm, 5.0);
  EXPECT_EQ(map[1].non_adaptive.successes, 2);
  EXPECT_EQ(map[2].non_adaptive.errors, 1);
  EXPECT_EQ(map[2].adaptive.attempts(), 2);
  EXPECT_TRUE(store.success_map(c.id, GraspSetting{"bottle", 5, "top"}).empty());

  const auto pairs = store.pairs(c.id);
  EXPECT_EQ(pairs.size(), 5u);  // the pair with the error is left out
  int both = 0;
  for (const auto& pr : pairs)
    both += pr.adaptive_success && pr.non_adaptive_success;
  EXPECT_EQ(both, 2);

  const auto cell = store.trials_of_cell(c.id, {"glue_stick", 2, "top"}, 5.0, 0.0);
  ASSERT_EQ(cell.size(), 4u);
  EXPECT_TRUE(cell[0].result.has_value());
  EXPECT_FALSE(cell[0].finished_at.empty());

  const auto tallies = store.tallies(c.id);
  ASSERT_EQ(tallies.size(), 2u);
  EXPECT_EQ(tallies[0].second.strategy, "adaptive");
  EXPECT_EQ(tallies[1].second.failures, 3);
}

TEST(TrialStore, QueryFiltersOnColumnsAndRefusesUnknownOnes) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), test::small_plan());
  for (const PlannedTrial& t : store.planned_trials(c.id, true))
    store.store_result(t.id, test::finished_result(t.offset_x_mm <= 0 ? "success" : "failure"));
  EXPECT_EQ(store.query(std::nullopt, {}).rows.size(), 12u);
  EXPECT_EQ(store.query("a", {{"outcome", "failure"}}).rows.size(), 4u);
  EXPECT_EQ(store.query("a", {{"offset_x_mm", "-5"}, {"strategy", "adaptive"}}).rows.size(), 2u);
  EXPECT_EQ(store.query(std::nullopt, {{"form", "3"}}).rows.size(), 0u);
  EXPECT_EQ(store.query("a", {}).columns, trial_results_columns());
  EXPECT_THROW(store.query("a", {{"colour", "red"}}), StorageError);
  EXPECT_THROW(store.query("a", {{"outcome; DROP TABLE trials", "x"}}), StorageError);
  EXPECT_THROW(store.query("zzz", {}), StorageError);
}

TEST(TrialStore, ReadOnlySqlRefusesWrites) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore(db).create_campaign(test::grid_campaign_info("a"), test::small_plan());
  const QueryResult r = run_readonly_sql(db, "SELECT count(*) AS n FROM trials");
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(r.columns[0], "n");
  EXPECT_EQ(std::get<std::int64_t>(r.rows[0][0]), 12);
  EXPECT_THROW(run_readonly_sql(db, "DELETE FROM trials"), StorageError);
  EXPECT_THROW(run_readonly_sql(db, "DROP VIEW trial_results"), StorageError);
  // transaction control reads nothing, though SQLite calls it read-only
  for (const char* sql : {"BEGIN", "COMMIT", "SAVEPOINT a", "RELEASE a", "ROLLBACK"})
    EXPECT_THROW(run_readonly_sql(db, sql), StorageError) << sql;
  // one statement only: a second one would be silently left unrun
  for (const char* two : {"SELECT 1; DELETE FROM results", "SELECT 1; SELECT 2", "SELECT 1; SELEKT",
                          "SELECT 1 -- note\n; SELECT 2"}) {
    try {
      run_readonly_sql(db, two);
      ADD_FAILURE() << "ran " << two;
    } catch (const StorageError& e) {
      EXPECT_NE(std::string(e.what()).find("more than one statement"), std::string::npos)
          << e.what();
    }
  }
  // blanks, semicolons and comments after the one statement are fine
  EXPECT_EQ(run_readonly_sql(db, "SELECT 7 AS n;  -- the answer\n;").rows.size(), 1u);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM trials"), 12);
}

// property: whatever order and duplication results arrive in, each trial has exactly one result
TEST(TrialStore, RandomDuplicatedStoresKeepOneResultPerTrial) {
  std::mt19937 rng(20261213);
  for (int round = 0; round < 20; ++round) {
    Database db = Database::open(":memory:", Database::Mode::kCreate);
    TrialStore store(db);
    const CampaignInfo c = store.create_campaign(test::grid_campaign_info("p"), test::small_plan());
    auto trials = store.planned_trials(c.id, false);
    std::vector<std::int64_t> ids;
    for (const auto& t : trials)
      for (int k = 0; k < 1 + static_cast<int>(rng() % 3); ++k)
        ids.push_back(t.id);
    std::shuffle(ids.begin(), ids.end(), rng);
    int stored = 0;
    for (std::int64_t id : ids)
      stored += store.store_result(id, test::finished_result("success"));
    EXPECT_EQ(stored, 12);
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM results"), 12);
    EXPECT_TRUE(store.planned_trials(c.id, true).empty());
  }
}

TEST(TrialStore, ReadersWorkWhileAWriterWrites) {
  TempDir dir;
  const auto path = dir / "busy.db";
  std::vector<PlannedTrial> plan;
  for (int i = 0; i < 400; ++i) {
    PlannedTrial t = test::small_plan()[0];
    t.position = i;
    t.offset_x_mm = i;
    plan.push_back(t);
  }
  std::int64_t id = 0;
  {
    Database db = Database::open(path, Database::Mode::kCreate);
    id = TrialStore(db).create_campaign(test::grid_campaign_info("busy"), plan).id;
  }
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Database db = Database::open(path, Database::Mode::kReadWrite);
    TrialStore store(db);
    for (const PlannedTrial& t : store.planned_trials(id, true))
      store.store_result(t.id, test::finished_result("success"));
    done = true;
  });
  Database ro = Database::open(path, Database::Mode::kReadOnly);
  TrialStore reader(ro);
  int last = 0;
  int reads = 0;
  while (!done || reads < 3) {
    const int now = reader.progress(id).done;  // would throw on "database is locked"
    EXPECT_GE(now, last);
    last = now;
    ++reads;
  }
  writer.join();
  EXPECT_EQ(reader.progress(id).done, 400);
}

}  // namespace
}  // namespace graspctl
