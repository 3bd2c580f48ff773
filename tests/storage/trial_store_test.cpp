// The trial store: campaigns and their revisions, swept settings, the engines and their pairs,
// results stored once, the read API, and readers working while a writer writes.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <random>
#include <thread>
#include <tuple>
#include <utility>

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

// test::small_plan() once per engine, ODE's first, the positions following on
std::vector<PlannedTrial> two_engine_plan() {
  std::vector<PlannedTrial> out;
  for (const char* engine : {"ode", "mujoco"}) {
    for (PlannedTrial t : test::small_plan()) {
      t.position = static_cast<int>(out.size());
      t.engine = engine;
      out.push_back(t);
    }
  }
  return out;
}

CampaignInfo with_backend(CampaignInfo c, std::string backend) {
  c.backend = std::move(backend);
  return c;
}

std::vector<PlannedTrial> with_engine(std::vector<PlannedTrial> plan, const std::string& engine) {
  for (PlannedTrial& t : plan)
    t.engine = engine;
  return plan;
}

TEST(TrialStore, TheEngineIsStoredAndARealHandHasNone) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo sim =
      store.create_campaign(test::grid_campaign_info("sim"), two_engine_plan());
  const auto trials = store.planned_trials(sim.id, false);
  ASSERT_EQ(trials.size(), 24u);
  for (const PlannedTrial& t : trials)
    EXPECT_EQ(t.engine, t.position < 12 ? "ode" : "mujoco") << t.position;
  EXPECT_EQ(store.planned_trial(trials[12].id).engine, "mujoco");
  ASSERT_TRUE(store.store_result(trials[0].id, test::finished_result("success")));
  ASSERT_TRUE(store.store_result(trials[12].id, test::finished_result("success")));
  const QueryResult rows = store.query("sim", {{"engine", "mujoco"}});
  ASSERT_EQ(rows.rows.size(), 1u);
  const auto k = static_cast<std::size_t>(
      std::find(rows.columns.begin(), rows.columns.end(), "engine") - rows.columns.begin());
  ASSERT_LT(k, rows.columns.size());
  EXPECT_EQ(rows.columns.at(k - 1), "strategy");
  EXPECT_EQ(rows.rows[0][k], SqlValue(std::string("mujoco")));
  EXPECT_THROW(store.query("sim", {{"engine", "bullet"}}), StorageError);

  // a real hand's trials have no engine: NULL in the table, empty when read
  const CampaignInfo hand =
      store.create_campaign(with_backend(test::grid_campaign_info("hand"), "can:can0"),
                            with_engine(test::small_plan(), ""));
  EXPECT_EQ(db.scalar_int(fmt::format(
                "SELECT count(*) FROM trials WHERE campaign_id = {} AND engine IS NULL", hand.id)),
            12);
  for (const PlannedTrial& t : store.planned_trials(hand.id, false))
    EXPECT_EQ(t.engine, "");
  // the emulator's simulated hand runs on an engine
  EXPECT_NO_THROW(store.create_campaign(with_backend(test::grid_campaign_info("emu"), "emulator"),
                                        with_engine(test::small_plan(), "mujoco")));

  // an engine that does not fit the backend is refused, and nothing of that campaign is stored
  const std::pair<CampaignInfo, std::vector<PlannedTrial>> bad[] = {
      {with_backend(test::grid_campaign_info("b1"), "can:can0"), test::small_plan()},
      {test::grid_campaign_info("b2"), with_engine(test::small_plan(), "")},
      {test::grid_campaign_info("b3"), with_engine(test::small_plan(), "bullet")},
      {with_backend(test::grid_campaign_info("b4"), "emulator"),
       with_engine(test::small_plan(), "")},
  };
  for (const auto& [info, plan] : bad) {
    try {
      store.create_campaign(info, plan);
      ADD_FAILURE() << info.name << " was stored";
    } catch (const StorageError& e) {
      EXPECT_NE(std::string(e.what()).find("engine"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(info.name), std::string::npos) << e.what();
    }
    EXPECT_FALSE(store.find_campaign(info.name)) << info.name;
  }
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM trials"), 24 + 12 + 12);
}

TEST(TrialStore, EnginesAreSettingsOfTheirOwn) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), two_engine_plan());
  // on ODE everything succeeds; on MuJoCo the non-adaptive trials fail
  for (const PlannedTrial& t : store.planned_trials(c.id, true)) {
    const bool fails = t.engine == "mujoco" && t.strategy == "non_adaptive";
    store.store_result(t.id, test::finished_result(fails ? "failure" : "success", "slid_out"));
  }
  const GraspSetting ode{"glue_stick", 2, "top", "{}", "ode"};
  const GraspSetting mujoco{"glue_stick", 2, "top", "{}", "mujoco"};
  EXPECT_EQ(store.settings(c.id), (std::vector<GraspSetting>{ode, mujoco}));

  const auto tallies = store.tallies(c.id);
  ASSERT_EQ(tallies.size(), 4u);
  EXPECT_EQ(tallies[0].first, ode);
  EXPECT_EQ(tallies[1].first, ode);
  EXPECT_EQ(tallies[1].second.strategy, "non_adaptive");
  EXPECT_EQ(tallies[1].second.successes, 6);
  EXPECT_EQ(tallies[3].first, mujoco);
  EXPECT_EQ(tallies[3].second.strategy, "non_adaptive");
  EXPECT_EQ(tallies[3].second.planned, 6);
  EXPECT_EQ(tallies[3].second.failures, 6);

  // strategy pairs only within one engine: 3 offsets x 2 repetitions on each
  const auto pairs = store.pairs(c.id);
  ASSERT_EQ(pairs.size(), 12u);
  for (const auto& p : pairs)
    EXPECT_EQ(p.non_adaptive_success, p.setting == ode);

  const auto map = store.success_map(c.id, mujoco);
  ASSERT_EQ(map.size(), 3u);
  for (const MapCell& cell : map) {
    EXPECT_EQ(cell.setting, mujoco);
    EXPECT_EQ(cell.adaptive.planned, 2);
    EXPECT_EQ(cell.adaptive.successes, 2);
    EXPECT_EQ(cell.non_adaptive.failures, 2);
  }
  EXPECT_EQ(store.success_map(c.id).size(), 6u);
  EXPECT_TRUE(store.success_map(c.id, GraspSetting{"glue_stick", 2, "top", "{}", ""}).empty());
  const auto cell = store.trials_of_cell(c.id, mujoco, 0.0, 0.0);
  ASSERT_EQ(cell.size(), 4u);
  for (const TrialRecord& r : cell)
    EXPECT_EQ(r.trial.engine, "mujoco");

  const auto quality = store.quality_records(c.id);
  ASSERT_EQ(quality.size(), 24u);
  EXPECT_EQ(quality[0].setting, ode);
  EXPECT_EQ(quality[23].setting, mujoco);

  // every trial has its twin on the other engine
  const auto twins = store.engine_pairs(c.id);
  ASSERT_EQ(twins.size(), 12u);
  const auto plan = store.planned_trials(c.id, false);
  for (std::size_t i = 0; i < twins.size(); ++i) {
    const EnginePair& p = twins[i];
    EXPECT_EQ(p.ode_trial_id, plan[i].id);
    EXPECT_EQ(p.mujoco_trial_id, plan[i + 12].id);
    EXPECT_EQ(p.setting, ode);
    EXPECT_EQ(p.strategy, plan[i].strategy);
    EXPECT_EQ(p.offset_x_mm, plan[i].offset_x_mm);
    EXPECT_EQ(p.repetition, plan[i].repetition);
    EXPECT_EQ(p.seed, plan[i].seed);
    EXPECT_TRUE(p.ode_success);
    EXPECT_TRUE(p.ode_reason.empty());
    EXPECT_EQ(p.mujoco_success, p.strategy == "adaptive");
    EXPECT_EQ(p.mujoco_reason, p.strategy == "adaptive" ? "" : "slid_out");
  }
  EXPECT_EQ(store.engine_pair_errors(c.id), 0);
}

TEST(TrialStore, EnginePairsLeaveOutAndCountErrors) {
  Database db = Database::open(":memory:", Database::Mode::kCreate);
  TrialStore store(db);
  const CampaignInfo c = store.create_campaign(test::grid_campaign_info("a"), two_engine_plan());
  const auto plan = store.planned_trials(c.id, false);
  // twins (0, 12): an error on ODE; (1, 13) on MuJoCo; (2, 14) on both; (3, 15) MuJoCo unfinished
  for (const PlannedTrial& t : plan) {
    const int twin = t.position % 12;
    const bool ode = t.engine == "ode";
    if (twin == 3 && !ode) continue;
    const bool error = (twin == 0 && ode) || (twin == 1 && !ode) || twin == 2;
    store.store_result(t.id, test::finished_result(error ? "error" : "success", "blow_up"));
  }
  const auto twins = store.engine_pairs(c.id);
  ASSERT_EQ(twins.size(), 8u);
  EXPECT_EQ(twins[0].ode_trial_id, plan[4].id);
  EXPECT_EQ(store.engine_pair_errors(c.id), 3);
  // with the last result in, the unfinished twin pairs too
  store.store_result(plan[15].id, test::finished_result("failure", "missed"));
  const auto more = store.engine_pairs(c.id);
  ASSERT_EQ(more.size(), 9u);
  EXPECT_EQ(more[0].mujoco_trial_id, plan[15].id);
  EXPECT_FALSE(more[0].mujoco_success);
  EXPECT_EQ(more[0].mujoco_reason, "missed");
  EXPECT_EQ(store.engine_pair_errors(c.id), 3);
  // a campaign that runs one engine only has no pairs
  const CampaignInfo one =
      store.create_campaign(test::grid_campaign_info("one"), test::small_plan());
  for (const PlannedTrial& t : store.planned_trials(one.id, true))
    store.store_result(t.id, test::finished_result("error"));
  EXPECT_TRUE(store.engine_pairs(one.id).empty());
  EXPECT_EQ(store.engine_pair_errors(one.id), 0);
}

// an engine pair's every field, comparable and printable
auto fields(const EnginePair& p) {
  return std::make_tuple(p.setting.object, p.setting.form, p.setting.approach, p.setting.params,
                         p.setting.engine, p.strategy, p.offset_x_mm, p.offset_y_mm, p.repetition,
                         p.seed, p.ode_trial_id, p.mujoco_trial_id, p.ode_success, p.mujoco_success,
                         p.ode_reason, p.mujoco_reason);
}

// every planned column but the id, the position and the engine
auto twin_key(const PlannedTrial& t) {
  return std::make_tuple(t.object, t.form, t.approach, t.params, t.strategy, t.offset_x_mm,
                         t.offset_y_mm, t.repetition, t.seed);
}

// a random trial: a copy of one of a few bases, now and then with one column changed (a near
// twin that must not pair), on a random engine
PlannedTrial random_trial(std::mt19937& rng, const std::vector<PlannedTrial>& bases) {
  auto pick = [&rng](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  PlannedTrial t = bases[static_cast<std::size_t>(pick(static_cast<int>(bases.size())))];
  if (pick(3) == 0) {
    switch (pick(9)) {
      case 0:
        t.object = t.object == "mug" ? "glue_stick" : "mug";
        break;
      case 1:
        t.form = t.form == 2 ? 3 : 2;
        break;
      case 2:
        t.approach = t.approach == "top" ? "side" : "top";
        break;
      case 3:
        t.params = t.params == "{}" ? encode_params({{"object.mass", 0.25}}) : "{}";
        break;
      case 4:
        t.strategy = t.strategy == "adaptive" ? "non_adaptive" : "adaptive";
        break;
      case 5:
        t.offset_x_mm += 2.5;
        break;
      case 6:
        t.offset_y_mm -= 2.5;
        break;
      case 7:
        t.repetition += 1;
        break;
      default:
        t.seed += 1;
        break;
    }
  }
  t.engine = pick(2) == 0 ? "ode" : "mujoco";
  return t;
}

PlannedTrial random_base(std::mt19937& rng) {
  auto pick = [&rng](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  PlannedTrial t;
  t.object = pick(2) == 0 ? "glue_stick" : "mug";
  t.form = pick(2) == 0 ? 2 : 5;
  t.approach = pick(2) == 0 ? "top" : "side";
  t.strategy = pick(2) == 0 ? "adaptive" : "non_adaptive";
  t.params = pick(2) == 0 ? "{}" : encode_params({{"object.friction", 0.5}});
  t.offset_x_mm = 5.0 * (pick(3) - 1);
  t.offset_y_mm = 5.0 * (pick(3) - 1);
  t.repetition = pick(2);
  t.seed = 100 + pick(3);
  return t;
}

// property: over random plans, engine_pairs() is exactly the finished ODE x MuJoCo trials equal in
// every other planned column, in plan order, and engine_pair_errors() the ones of them with an
// error; another campaign's twins never pair
TEST(TrialStore, RandomPlansPairExactlyTheTrialsThatDifferOnlyInTheEngine) {
  std::mt19937 rng(20270107);
  int total_pairs = 0;
  int total_errors = 0;
  for (int round = 0; round < 300; ++round) {
    auto pick = [&rng](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
    std::vector<PlannedTrial> bases(static_cast<std::size_t>(1 + pick(6)));
    for (PlannedTrial& b : bases)
      b = random_base(rng);
    std::vector<PlannedTrial> plan(static_cast<std::size_t>(pick(41)));
    for (std::size_t i = 0; i < plan.size(); ++i) {
      plan[i] = random_trial(rng, bases);
      plan[i].position = static_cast<int>(i);
    }
    Database db = Database::open(":memory:", Database::Mode::kCreate);
    TrialStore store(db);
    const CampaignInfo c = store.create_campaign(test::grid_campaign_info("p"), plan);
    // the same trials on the other engine, in a campaign of their own, every one finished
    const CampaignInfo other = store.create_campaign(test::grid_campaign_info("q"), [&] {
      std::vector<PlannedTrial> flipped = plan;
      for (PlannedTrial& t : flipped)
        t.engine = t.engine == "ode" ? "mujoco" : "ode";
      return flipped;
    }());
    for (const PlannedTrial& t : store.planned_trials(other.id, true))
      store.store_result(t.id, test::finished_result("success"));
    // outcomes: unfinished, success, failure (one of two reasons) or error
    const std::vector<PlannedTrial> stored = store.planned_trials(c.id, false);
    std::vector<std::optional<StoredResult>> results(stored.size());
    for (std::size_t i = 0; i < stored.size(); ++i) {
      const int kind = pick(5);
      if (kind == 0) continue;
      results[i] = kind <= 2 ? test::finished_result("success")
                   : kind == 3
                       ? test::finished_result("failure", pick(2) == 0 ? "missed" : "tipped")
                       : test::finished_result("error", "blow_up");
      ASSERT_TRUE(store.store_result(stored[i].id, *results[i]));
    }
    // the pairs by their definition, every ODE trial against every MuJoCo trial
    std::vector<decltype(fields(EnginePair{}))> expected;
    int errors = 0;
    for (std::size_t i = 0; i < stored.size(); ++i) {
      for (std::size_t j = 0; j < stored.size(); ++j) {
        const PlannedTrial& a = stored[i];
        const PlannedTrial& b = stored[j];
        if (a.engine != "ode" || b.engine != "mujoco" || twin_key(a) != twin_key(b)) continue;
        if (!results[i] || !results[j]) continue;
        if (results[i]->outcome == "error" || results[j]->outcome == "error") {
          ++errors;
          continue;
        }
        EnginePair p;
        p.setting = {a.object, a.form, a.approach, a.params, "ode"};
        p.strategy = a.strategy;
        p.offset_x_mm = a.offset_x_mm;
        p.offset_y_mm = a.offset_y_mm;
        p.repetition = a.repetition;
        p.seed = a.seed;
        p.ode_trial_id = a.id;
        p.mujoco_trial_id = b.id;
        p.ode_success = results[i]->outcome == "success";
        p.mujoco_success = results[j]->outcome == "success";
        p.ode_reason = results[i]->failure_reason;
        p.mujoco_reason = results[j]->failure_reason;
        expected.push_back(fields(p));
      }
    }
    std::vector<decltype(fields(EnginePair{}))> got;
    for (const EnginePair& p : store.engine_pairs(c.id))
      got.push_back(fields(p));
    EXPECT_EQ(got, expected) << "round " << round;
    EXPECT_EQ(store.engine_pair_errors(c.id), errors) << "round " << round;
    total_pairs += static_cast<int>(expected.size());
    total_errors += errors;
  }
  // the rounds met many pairs and many errors, not only empty plans
  EXPECT_GT(total_pairs, 500);
  EXPECT_GT(total_errors, 200);
  RecordProperty("engine_pairs", total_pairs);
  RecordProperty("engine_pair_errors", total_errors);
}

}  // namespace
}  // namespace graspctl
