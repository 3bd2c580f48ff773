// Runs of one campaign at once, through the binary on one database file: two runs share the
// trials (each takes only trials nobody else runs, none is simulated twice, both end saying the
// campaign is done), a killed run's trials are taken over by the next, and readers (query,
// summary, campaign show) in a loop beside a run always succeed.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "tests/reliability/child.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

// "ran N trials on ..." of a run's output
int ran(const std::string& err) {
  std::smatch m;
  static const std::regex kRan("ran (\\d+) trials on");
  return std::regex_search(err, m, kRan) ? std::stoi(m[1]) : -1;
}

class Concurrency : public ::testing::Test {
 protected:
  void SetUp() override { std::ofstream(plan_) << short_campaign("shared", 4, 3); }
  std::vector<std::string> run_args(int jobs = 1) const {
    return {"campaign",   "run",    plan_.string(),      "--db",
            db_.string(), "--jobs", std::to_string(jobs)};
  }
  void expect_complete_and_single() const {
    EXPECT_EQ(integrity(db_), "ok");
    EXPECT_EQ(count_of(db_, "SELECT count(*) FROM results"), 24);
    EXPECT_EQ(count_of(db_,
                       "SELECT count(*) FROM trials t WHERE (SELECT count(*) FROM results "
                       "r WHERE r.trial_id = t.id) != 1"),
              0);
    EXPECT_EQ(runners_and_claims(db_), std::make_pair(0LL, 0LL));
  }
  TempDir dir_;
  std::filesystem::path plan_ = dir_ / "shared.toml";
  std::filesystem::path db_ = dir_ / "shared.db";
};

TEST_F(Concurrency, TwoRunsAtOnceShareTheTrialsAndBothEndDone) {
  // both start on no file: one stores the plan, the other finds it stored
  Child a(run_args());
  Child b(run_args());
  const std::optional<int> sa = a.wait(std::chrono::seconds(120));
  const std::optional<int> sb = b.wait(std::chrono::seconds(120));
  ASSERT_TRUE(sa && sb);
  EXPECT_EQ(*sa, 0) << a.err();
  EXPECT_EQ(*sb, 0) << b.err();
  for (const Child* c : {&a, &b})
    EXPECT_NE(c->out().find("campaign shared revision 1: all 24 trials done"), std::string::npos)
        << c->out() << c->err();
  // every trial simulated once: what the two ran adds up to the plan
  EXPECT_EQ(ran(a.err()) + ran(b.err()), 24) << a.err() << "\n" << b.err();
  EXPECT_GT(ran(a.err()), 0);
  EXPECT_GT(ran(b.err()), 0);
  const std::string both = a.err() + b.err();
  EXPECT_NE(both.find("runs this campaign too"), std::string::npos) << both;
  expect_complete_and_single();
  // the figures go to the test report (--gtest_output=xml), not to the console
  RecordProperty("first_run_trials", ran(a.err()));
  RecordProperty("second_run_trials", ran(b.err()));
}

TEST_F(Concurrency, AKilledRunsTrialsAreTakenOverByTheNext) {
  Child a(run_args(2));
  // killed once it has stored a trial and holds two others
  ASSERT_TRUE(wait_for_two_in_progress(db_));
  a.signal(SIGKILL);
  ASSERT_EQ(a.wait(std::chrono::seconds(10)), 128 + SIGKILL);
  ASSERT_EQ(count_of(db_, "SELECT count(*) FROM claims"), 2);
  const Timed b = run_with_deadline(run_args(2), 120.0);
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.err.find(fmt::format("taking over from graspctl pid {} on host ", a.pid())),
            std::string::npos)
      << b.err;
  EXPECT_NE(b.err.find(fmt::format("process {} is gone; its 2 trials in progress run again here",
                                   a.pid())),
            std::string::npos)
      << b.err;
  expect_complete_and_single();
}

TEST_F(Concurrency, ReadersInALoopBesideARunAlwaysSucceed) {
  Child run(run_args(1));
  int reads = 0;
  long long last = 0;
  while (!run.wait(std::chrono::milliseconds(0))) {
    if (!std::filesystem::exists(db_)) continue;
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"query", "--db", db_.string(), "--campaign", "shared", "--csv"},
          std::vector<std::string>{"summary", "--db", db_.string(), "--campaign", "shared"},
          std::vector<std::string>{"campaign", "show", "shared", "--db", db_.string()}}) {
      const Timed t = run_with_deadline(args, 30.0);
      // the campaign's plan may not be stored yet at the first reads, nor the schema: the runner's
      // sqlite3_open makes the file before its first transaction writes a page (met once in four
      // full runs of the suite: a reader came in that gap)
      if (t.err.find("no campaign") != std::string::npos ||
          (reads == 0 && t.err.find("(empty file)") != std::string::npos))
        continue;
      ASSERT_EQ(t.status, 0) << fmt::format("{}\n{}", fmt::join(args, " "), t.err);
      EXPECT_EQ(t.err, "") << fmt::format("{}", fmt::join(args, " "));
      ++reads;
      if (args[0] == "query") {
        const long long rows = std::count(t.out.begin(), t.out.end(), '\n') - 1;
        EXPECT_GE(rows, last);
        last = rows;
      }
    }
  }
  EXPECT_EQ(run.wait(std::chrono::seconds(0)), 0) << run.err();
  EXPECT_GT(reads, 3);
  expect_complete_and_single();
  RecordProperty("reads_beside_a_run", reads);
}

}  // namespace
}  // namespace graspctl::test
