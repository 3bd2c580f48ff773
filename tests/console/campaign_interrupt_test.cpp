// Ctrl-C during `graspctl campaign run` on a real-hand backend, through the binary: the emulator
// rehearsal campaign runs with a terminal on its stdin, the operator gives the go, and SIGINT comes
// while the fingers close (at once after the go: from the go on Ctrl-C is an emergency stop). The
// hand stops at once, the trial is stored as an error (emergency_stop) with nothing of a verdict,
// the run ends with exit status 130, and the same command resumes with the next trial without
// touching the stored one.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <string>
#include <vector>

#include "storage/database.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

// the guide's prompts and its line once the operator has given the go
constexpr const char* kPlace = "Enter to run the trial";
constexpr const char* kOutcome = "outcome s(uccess)";
constexpr const char* kClosing = "running: the fingers close";

struct StoredTrial {
  double offset_x_mm = 0.0;
  std::string outcome, reason;
  bool judged = false;  // judged_by or note set
};

// the stored results, by their trial's offset
std::vector<StoredTrial> stored(const std::filesystem::path& db_path) {
  Database db = Database::open(db_path, Database::Mode::kReadOnly);
  Statement s = db.prepare(
      "SELECT offset_x_mm, outcome, failure_reason, judged_by IS NOT NULL OR note IS NOT NULL "
      "FROM trial_results ORDER BY offset_x_mm");
  std::vector<StoredTrial> rows;
  while (s.step())
    rows.push_back(
        StoredTrial{s.column_double(0), s.column_text(1), s.column_text(2), s.column_int(3) != 0});
  return rows;
}

class CampaignInterrupt : public ::testing::Test {
 protected:
  void SetUp() override { std::ofstream(plan_) << rehearsal_campaign(); }
  ProcessResult run(const std::vector<TerminalStep>& steps) const {
    return run_process_with_operator(
        {GRASPCTL_BINARY, "campaign", "run", plan_.string(), "--db", db_.string()}, steps);
  }
  TempDir dir_;
  std::filesystem::path plan_ = dir_ / "rehearsal.toml";
  std::filesystem::path db_ = dir_ / "hand.db";
};

TEST_F(CampaignInterrupt, CtrlCWhileTheFingersCloseIsAnEmergencyStopStoredAsAnErrorThenResumed) {
  // the go, then Ctrl-C at once: from the go on the fingers close
  ProcessResult r = run({{kPlace, "\n"}, {kClosing, "", SIGINT}});
  EXPECT_EQ(r.status, 130) << r.err;
  EXPECT_NE(r.err.find("stored: error (emergency_stop) judged by -; 1/2 trials done"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("stopped: 1 of 2 trials remain; run the same command again to resume"),
            std::string::npos)
      << r.err;
  // the hand stopped before it held anything: no verdict was asked, the next trial never began
  EXPECT_EQ(r.err.find(kOutcome), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("x = 10.0 mm"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  // one result, the first trial's, an error without a verdict; the file is sound
  const auto expect_only_the_error = [&] {
    const std::vector<StoredTrial> rows = stored(db_);
    ASSERT_EQ(rows.size(), 1U);
    EXPECT_EQ(rows[0].offset_x_mm, 0.0);
    EXPECT_EQ(rows[0].outcome, "error");
    EXPECT_EQ(rows[0].reason, "emergency_stop");
    EXPECT_FALSE(rows[0].judged);
    Database db = Database::open(db_, Database::Mode::kReadOnly);
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM results").value_or(-1), 1);
    Statement check = db.prepare("PRAGMA quick_check");
    ASSERT_TRUE(check.step());
    EXPECT_EQ(check.column_text(0), "ok");
  };
  ASSERT_NO_FATAL_FAILURE(expect_only_the_error());

  // resumed: the trial at x = 10 mm asks for its object (the operator stops there); the one at
  // x = 0 is not run again and its stored error stays as it was
  r = run({{kPlace, "q\n"}});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("1 of 2 trials done, resuming"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("place the object at x = 10.0 mm"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("x = 0.0 mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stopped by the operator: 1 of 2 trials remain"), std::string::npos)
      << r.err;
  ASSERT_NO_FATAL_FAILURE(expect_only_the_error());
}

}  // namespace
}  // namespace graspctl::test
