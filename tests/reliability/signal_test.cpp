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

}  // namespace
}  // namespace graspctl::test
