// SIGINT and SIGTERM during `graspctl campaign run`, through the binary: the run stops after the
// trials in progress, each of them stored, says how many trials remain (the truth, from the
// file), exits 130, leaves no -wal or -shm beside the file and no claim in it; two quick SIGINTs
// end it at once, losing only the trials in progress, also without leaving files behind. The
// time from the signal to the end is measured and printed.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/reliability/child.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

// a stop waits for the trials in progress: a short trial takes well under this on a busy machine
constexpr double kStopDeadlineS = 20.0;

class Signals : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override { std::ofstream(plan_) << short_campaign("signals", 4, 3); }
  std::vector<std::string> run_args() const {
    return {"campaign", "run", plan_.string(), "--db", db_.string(), "--jobs", "2"};
  }
  void wait_for_work() const {
    ASSERT_TRUE(wait_for_two_in_progress(db_)) << "the run never came to run two trials";
  }
  void expect_clean_file() const {
    EXPECT_FALSE(std::filesystem::exists(db_.string() + "-wal"));
    EXPECT_FALSE(std::filesystem::exists(db_.string() + "-shm"));
    EXPECT_EQ(integrity(db_), "ok");
    EXPECT_EQ(runners_and_claims(db_), std::make_pair(0LL, 0LL));
  }
  TempDir dir_;
  std::filesystem::path plan_ = dir_ / "signals.toml";
  std::filesystem::path db_ = dir_ / "signals.db";
};

TEST_P(Signals, StopAfterTheTrialsInProgressStoredAndTellTheTruth) {
  Child run(run_args());
  ASSERT_NO_FATAL_FAILURE(wait_for_work());
  const long long before = count_of(db_, "SELECT count(*) FROM results");
  const auto t0 = std::chrono::steady_clock::now();
  run.signal(GetParam());
  const std::optional<int> status = run.wait(std::chrono::duration<double>(kStopDeadlineS));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(status.has_value()) << "no end " << kStopDeadlineS << " s after the signal";
  EXPECT_EQ(*status, 130) << run.err();
  const long long after = count_of(db_, "SELECT count(*) FROM results");
  // the two trials in progress were finished and stored (one more may have been stored between
  // the look and the signal)
  EXPECT_GE(after, before + 2);
  EXPECT_NE(run.err().find(fmt::format("stopped: {} of 24 trials remain; run the same command "
                                       "again to resume",
                                       24 - after)),
            std::string::npos)
      << run.err();
  expect_clean_file();
  const Timed resume = run_with_deadline(run_args(), 120.0);
  ASSERT_EQ(resume.status, 0) << resume.err;
  EXPECT_EQ(count_of(db_, "SELECT count(*) FROM results"), 24);
  // the figures go to the test report (--gtest_output=xml), not to the console
  RecordProperty("seconds_to_stop", fmt::format("{:.2f}", seconds));
  RecordProperty("trials_stored_by_then", static_cast<int>(after));
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, Signals, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& param) {
                           return std::string(param.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

using DoubleSignal = Signals;

TEST_F(DoubleSignal, TwoQuickSigintsEndAtOnceAndLeaveNoFilesBehind) {
  Child run(run_args());
  ASSERT_NO_FATAL_FAILURE(wait_for_work());
  const long long before = count_of(db_, "SELECT count(*) FROM results");
  const auto t0 = std::chrono::steady_clock::now();
  run.signal(SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  run.signal(SIGINT);
  const std::optional<int> status = run.wait(std::chrono::duration<double>(kStopDeadlineS));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 130) << run.err();
  const long long after = count_of(db_, "SELECT count(*) FROM results");
  EXPECT_LE(after, before + 2);
  EXPECT_NE(run.err().find(fmt::format("stopped: {} of 24 trials remain", 24 - after)),
            std::string::npos)
      << run.err();
  expect_clean_file();
  const Timed resume = run_with_deadline(run_args(), 120.0);
  ASSERT_EQ(resume.status, 0) << resume.err;
  EXPECT_EQ(count_of(db_, "SELECT count(*) FROM results"), 24);
  RecordProperty("seconds_to_stop", fmt::format("{:.3f}", seconds));
}

// a plan of 400,000 trials: seconds to store, so that a signal meets it being stored
std::string large_plan() {
  return "name = \"large\"\nobjects = [\"glue_stick\"]\nforms = [2]\napproaches = "
         "[\"top\"]\nrepetitions = 2\n[random]\ncount = 100000\nradius_mm = 10\n";
}

// waits until the plan is being stored: its -wal has grown past a megabyte
bool wait_for_storing(const std::filesystem::path& db, double timeout_s = 60.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::error_code ec;
  while (std::chrono::steady_clock::now() < end) {
    const auto size = std::filesystem::file_size(db.string() + "-wal", ec);
    if (!ec && size > (1U << 20U)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

class StoringSignals : public ::testing::TestWithParam<int> {};

// a signal while the plan is stored: exit 130, nothing of the plan kept, the file closed cleanly;
// a database file the command created is gone, one that was there keeps what it held
TEST_P(StoringSignals, LeaveNothingOfThePlanAndNoFileTheCommandMade) {
  TempDir dir;
  std::ofstream(dir / "large.toml") << large_plan();
  std::ofstream(dir / "small.toml") << short_campaign("small", 1, 1);
  const auto existing = dir / "existing.db";
  ASSERT_EQ(run_with_deadline(
                {"campaign", "run", (dir / "small.toml").string(), "--db", existing.string()})
                .status,
            0);
  const auto kept = result_rows(existing);
  for (const auto& db : {dir / "new.db", existing}) {
    Child run({"campaign", "run", (dir / "large.toml").string(), "--db", db.string()});
    ASSERT_TRUE(wait_for_storing(db)) << run.err();
    const auto t0 = std::chrono::steady_clock::now();
    run.signal(GetParam());
    const std::optional<int> status = run.wait(std::chrono::duration<double>(kStopDeadlineS));
    ASSERT_TRUE(status.has_value()) << "no end after the signal";
    EXPECT_EQ(*status, 130) << run.err();
    EXPECT_NE(run.err().find("nothing of it was stored"), std::string::npos) << run.err();
    EXPECT_FALSE(std::filesystem::exists(db.string() + "-wal")) << db;
    EXPECT_FALSE(std::filesystem::exists(db.string() + "-shm")) << db;
    if (db == existing) {
      EXPECT_EQ(integrity(db), "ok");
      EXPECT_EQ(result_rows(db), kept);
      EXPECT_EQ(count_of(db, "SELECT count(*) FROM campaigns"), 1);
    } else {
      EXPECT_FALSE(std::filesystem::exists(db)) << "the new database file was left";
    }
    RecordProperty(
        db == existing ? "seconds_to_stop_existing" : "seconds_to_stop_new",
        fmt::format("{:.2f}",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  }
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, StoringSignals, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& param) {
                           return std::string(param.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

// a signal during a read: the statement is interrupted, the database closed as ever (no -wal or
// -shm left beside it, which a killed reader leaves), exit 130
TEST_P(StoringSignals, AReadStoppedBySignalClosesTheDatabaseCleanly) {
  TempDir dir;
  std::ofstream(dir / "small.toml") << short_campaign("small", 1, 1);
  const auto db = dir / "small.db";
  ASSERT_EQ(
      run_with_deadline({"campaign", "run", (dir / "small.toml").string(), "--db", db.string()})
          .status,
      0);
  // a query that never ends by itself
  const std::string endless =
      "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n) SELECT count(*) FROM n";
  Child read({"query", "--db", db.string(), "--sql", endless});
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!std::filesystem::exists(db.string() + "-shm") && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  read.signal(GetParam());
  const std::optional<int> status = read.wait(std::chrono::duration<double>(kStopDeadlineS));
  ASSERT_TRUE(status.has_value()) << "no end after the signal";
  EXPECT_EQ(*status, 130) << read.err();
  EXPECT_FALSE(std::filesystem::exists(db.string() + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(db.string() + "-shm"));
  EXPECT_EQ(integrity(db), "ok");
}

// far more workers than an address-space limit leaves room for: fewer start, the run says so
// and ends normally (it crashed with std::bad_alloc and left its runner, claims and WAL)
TEST(MemoryLimit, FewerWorkersStartAndTheRunSaysSoAndEndsCleanly) {
  TempDir dir;
  std::ofstream(dir / "c.toml") << short_campaign("limited", 4, 2);
  const auto db = dir / "limited.db";
  const Timed t = run_with_deadline(
      {"campaign", "run", (dir / "c.toml").string(), "--db", db.string(), "--jobs", "210"}, 300.0,
      {"prlimit", "--as=1200000000", "--"});
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.err.find("instead of 16: the address-space limit of this process"), std::string::npos)
      << t.err;
  EXPECT_EQ(count_of(db, "SELECT count(*) FROM results"), 16);
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(runners_and_claims(db), std::make_pair(0LL, 0LL));
  EXPECT_FALSE(std::filesystem::exists(db.string() + "-wal"));
}

}  // namespace
}  // namespace graspctl::test
