// Runners and claims: two runners of one campaign take disjoint trials, a runner that is gone is
// found stale from evidence (its process is gone or is another one, its host was restarted, its
// heartbeat is old on another host) and its trials are taken over, a hand's campaign has one
// runner; and the migration of a version 4 file to version 5, which adds the two tables.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>
#include <string>
#include <vector>

#include "storage/database.hpp"
#include "storage/runner_claims.hpp"
#include "storage/schema.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/process.hpp"
#include "tests/support/trial_builders.hpp"

namespace graspctl {
namespace {

using test::TempDir;

// a campaign of six trials: forms 2, 5, 3, 2, 5, 3 at positions 0 to 5
std::int64_t six_trials(TrialStore& store, const std::string& backend = "sim") {
  CampaignInfo c = test::grid_campaign_info("six", 10.0);
  c.backend = backend;
  std::vector<PlannedTrial> plan;
  for (int i = 0; i < 6; ++i) {
    PlannedTrial t;
    t.position = i;
    t.object = "glue_stick";
    t.form = std::vector<int>{2, 5, 3}[static_cast<std::size_t>(i % 3)];
    t.approach = "top";
    t.strategy = "adaptive";
    t.repetition = i;
    t.seed = 7;
    plan.push_back(t);
  }
  return store.create_campaign(c, plan).id;
}

// the id of a process that has ended and been collected
std::int64_t ended_pid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

struct ClaimsFixture : ::testing::Test {
  TempDir dir;
  Database db = Database::open(dir / "claims.db", Database::Mode::kCreate);
  TrialStore store{db};
  std::int64_t campaign = six_trials(store);
  int runner_rows() {
    return static_cast<int>(db.scalar_int("SELECT count(*) FROM runners").value_or(-1));
  }
};

TEST_F(ClaimsFixture, TwoRunnersTakeDisjointTrialsMostFingersFirst) {
  RunnerClaims a(db, campaign);
  RunnerClaims b(db, campaign);
  std::vector<int> positions;
  std::set<std::int64_t> ids;
  for (int i = 0; i < 3; ++i) {
    for (RunnerClaims* r : {&a, &b}) {
      const auto t = r->claim_next();
      ASSERT_TRUE(t.has_value());
      positions.push_back(t->position);
      ids.insert(t->id);
    }
  }
  EXPECT_EQ(ids.size(), 6U);
  EXPECT_EQ(positions, (std::vector<int>{1, 4, 2, 5, 0, 3}));
  EXPECT_FALSE(a.claim_next().has_value());
  EXPECT_EQ(a.others().size(), 1U);
  EXPECT_EQ(a.others().at(0).claims, 3);
  EXPECT_EQ(a.claimed_by_others(), 3);
}

TEST_F(ClaimsFixture, StoringDropsTheClaimAndASecondResultIsRefused) {
  RunnerClaims a(db, campaign);
  const auto t = a.claim_next();
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(a.store(t->id, test::finished_result("success")));
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM claims"), 0);
  EXPECT_FALSE(a.store(t->id, test::finished_result("success")));
  EXPECT_EQ(a.planned_and_unfinished(), std::make_pair(6, 5));
  // a released claim is free for the next runner
  const auto u = a.claim_next();
  ASSERT_TRUE(u.has_value());
  a.release(u->id);
  RunnerClaims b(db, campaign);
  EXPECT_EQ(b.claim_next()->id, u->id);
}

TEST_F(ClaimsFixture, ARunnerThatEndsDeletesItsRowAndClaims) {
  {
    RunnerClaims a(db, campaign);
    ASSERT_TRUE(a.claim_next().has_value());
    EXPECT_EQ(runner_rows(), 1);
  }
  EXPECT_EQ(runner_rows(), 0);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM claims"), 0);
}

TEST_F(ClaimsFixture, AGoneProcessOnThisHostIsTakenOver) {
  ProcessIdentity gone = this_process();
  gone.pid = ended_pid();
  auto dead = std::make_unique<RunnerClaims>(db, campaign, false, gone);
  for (int i = 0; i < 6; ++i)
    ASSERT_TRUE(dead->claim_next().has_value());
  // its rows stay, as a killed process leaves them
  db.exec("CREATE TEMP TABLE kept AS SELECT * FROM runners");
  db.exec("CREATE TEMP TABLE kept_claims AS SELECT * FROM claims");
  dead.reset();
  db.exec("INSERT INTO runners SELECT * FROM kept; INSERT INTO claims SELECT * FROM kept_claims");

  RunnerClaims alive(db, campaign);
  const std::vector<TakenOver> taken = alive.take_taken_over();
  ASSERT_EQ(taken.size(), 1U);
  EXPECT_EQ(taken[0].runner.process.pid, gone.pid);
  EXPECT_EQ(taken[0].runner.claims, 6);
  EXPECT_EQ(taken[0].reason, fmt::format("process {} is gone", gone.pid));
  EXPECT_EQ(runner_rows(), 1);
  for (int i = 0; i < 6; ++i)
    EXPECT_TRUE(alive.claim_next().has_value());
}

TEST(RunnerStale, EvidenceDecides) {
  const ProcessIdentity self = this_process();
  ASSERT_GT(self.start_ticks, 0);
  RunnerRecord r;
  r.process = self;
  EXPECT_EQ(stale_reason(r, self), "");
  r.process.start_ticks = self.start_ticks + 1;
  EXPECT_EQ(stale_reason(r, self),
            fmt::format("process {} is gone (that id now belongs to a later process)", self.pid));
  r.process = self;
  r.process.boot_id = "another boot";
  EXPECT_EQ(stale_reason(r, self), "its host has been restarted since");
  // on another host only the heartbeat tells
  r.process = self;
  r.process.host = self.host + "-other";
  r.process.pid = ended_pid();
  r.heartbeat_age_s = 59.0;
  EXPECT_EQ(stale_reason(r, self, 60.0), "");
  r.heartbeat_age_s = 61.0;
  EXPECT_EQ(stale_reason(r, self, 60.0), "its last heartbeat is 61 s old (more than 60 s)");
}

TEST_F(ClaimsFixture, AnotherHostsRunnerIsStaleOnlyOnceItsHeartbeatIsOld) {
  ProcessIdentity far = this_process();
  far.host += "-far";
  RunnerClaims remote(db, campaign, false, far);
  ASSERT_TRUE(remote.claim_next().has_value());
  {
    RunnerClaims here(db, campaign);
    EXPECT_TRUE(here.take_taken_over().empty());
    EXPECT_EQ(here.others().size(), 1U);
  }
  db.exec("UPDATE runners SET heartbeat_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now', '-61 seconds')");
  RunnerClaims here(db, campaign);
  const std::vector<TakenOver> taken = here.take_taken_over();
  ASSERT_EQ(taken.size(), 1U);
  EXPECT_EQ(taken[0].runner.process.host, far.host);
  EXPECT_TRUE(here.others().empty());
  // the heartbeat renews the age
  remote.heartbeat();
}

TEST(RunnerExclusive, AHandsCampaignRefusesASecondLiveRunnerByName) {
  TempDir dir;
  Database db = Database::open(dir / "hand.db", Database::Mode::kCreate);
  TrialStore store(db);
  const std::int64_t campaign = six_trials(store, "emulator");
  RunnerClaims first(db, campaign, true);
  try {
    RunnerClaims second(db, campaign, true);
    ADD_FAILURE() << "a second runner of a hand's campaign was registered";
  } catch (const StorageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fmt::format("campaign 'six' revision 1 is being run by graspctl pid {} on "
                                    "host {} since ",
                                    getpid(), this_process().host)),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("backend 'emulator' is one hand"), std::string::npos) << what;
  }
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM runners"), 1);
}

// a version 4 file, as the SQL of its migrations wrote it, with one campaign, trial and result
void write_version4_file(const std::filesystem::path& path) {
  std::string sql;
  for (int v = 1; v <= 4; ++v)
    sql += schema::migration(v);
  sql += fmt::format(R"sql(
PRAGMA application_id = {};
PRAGMA user_version = 4;
INSERT INTO campaigns (id, name, revision, backend, placement, grid_step_mm, plan)
  VALUES (1, 'four', 1, 'sim', 'grid', 10.0, '{{}}');
INSERT INTO trials VALUES (1, 1, 0, 'glue_stick', 2, 'top', 'adaptive', 10.0, 0.0, 0, 3, '{{}}');
INSERT INTO trials VALUES (2, 1, 1, 'glue_stick', 2, 'top', 'non_adaptive', 10.0, 0.0, 0, 3, '{{}}');
INSERT INTO results (trial_id, outcome, finished_at) VALUES (1, 'success', '2026-02-03T04:05:06.789Z');
)sql",
                     kApplicationId);
  test::write_raw_database(path, sql);
}

TEST(Migration, Version4FileGetsRunnersAndClaimsAndKeepsItsRows) {
  TempDir dir;
  const auto path = dir / "v4.db";
  ASSERT_NO_FATAL_FAILURE(write_version4_file(path));
  EXPECT_THROW(Database::open(path, Database::Mode::kReadOnly), StorageError);
  Database db = Database::open(path, Database::Mode::kReadWrite);
  EXPECT_EQ(db.schema_version(), kSchemaVersion);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM sqlite_schema WHERE name IN ('runners', "
                          "'claims', 'trials_by_run_order')"),
            3);
  TrialStore store(db);
  EXPECT_EQ(store.progress(1).done, 1);
  EXPECT_EQ(store.query(std::string("four"), {}).rows.size(), 1U);
  RunnerClaims runner(db, 1);
  const auto t = runner.claim_next();
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->id, 2);
  EXPECT_TRUE(runner.store(t->id, test::finished_result("success")));
  EXPECT_EQ(store.progress(1).done, 2);
  // every trial has its result now: none is free
  EXPECT_EQ(runner.claim_next(), std::nullopt);
}

TEST(Process, StartTicksTellAProcessFromALaterOneOfTheSameId) {
  EXPECT_EQ(process_start_ticks(getpid()), this_process().start_ticks);
  EXPECT_EQ(process_start_ticks(ended_pid()), std::nullopt);
  ASSERT_TRUE(process_start_ticks(1).has_value());
  EXPECT_LE(*process_start_ticks(1), this_process().start_ticks);
}

}  // namespace
}  // namespace graspctl
