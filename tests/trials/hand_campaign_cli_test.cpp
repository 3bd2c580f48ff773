// `graspctl campaign run` on an emulator campaign (the real-hand path without the hand), through
// the binary with the operator's answers typed on a terminal as the prompts ask for them: the
// prompts guide the operator, the verdicts land in the database with the operator's name, summary
// and query show them; a stop stores nothing, and without a terminal the run is refused before
// anything is stored.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "storage/database.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/operator_terminal.hpp"
#include "tests/support/process.hpp"

namespace graspctl {
namespace {

using test::rehearsal_campaign;
using test::run_graspctl;
using test::run_graspctl_on_terminal;
using test::run_graspctl_with_operator;
using test::TempDir;

// the prompts of the guide
constexpr const char* kPlace = "Enter to run the trial";
constexpr const char* kOutcome = "outcome s(uccess)";
constexpr const char* kReason = "reason (";
constexpr const char* kNote = "note (Enter for none)";
constexpr const char* kManual = "a manual bump or pull";

const std::string kPlan = rehearsal_campaign();

struct Files {
  TempDir dir;
  std::filesystem::path plan = dir / "rehearsal.toml";
  std::filesystem::path db = dir / "hand.db";
  Files() { std::ofstream(plan) << kPlan; }
  std::vector<std::string> run_args(std::vector<std::string> extra = {}) const {
    std::vector<std::string> a{"campaign", "run", plan.string(), "--db", db.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::int64_t count(const std::string& sql) const {
    Database d = Database::open(db, Database::Mode::kReadOnly);
    return d.scalar_int(sql).value_or(-1);
  }
};

TEST(HandCampaignCli, TheOperatorsAnswersAreStoredWithTheOperatorsName) {
  Files f;
  // trial 1 a failure with its reason and note (and a stray Enter while the fingers close, which
  // answers nothing), trial 2 a success with the whole verdict typed at once: a manual pull held
  const auto r = run_graspctl_with_operator(f.run_args({"--operator", "bea"}),
                                            {{kPlace, "\n\n"},
                                             {kOutcome, "f\n"},
                                             {kReason, "slid_out\n"},
                                             {kNote, "it turned in the hand\n"},
                                             {kPlace, "\n"},
                                             {kOutcome, "s\nh\n\n"}});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("(ignored: typed while no question was asked)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("all 2 trials done, adaptive 1/2"), std::string::npos) << r.out;
  // the guide said where to put the object, and what the hand measured
  EXPECT_NE(r.err.find("place the object at x = 10.0 mm, y = 0.0 mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("first contact:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ran 2 trials on 1 worker"), std::string::npos) << r.err;
  EXPECT_EQ(f.count("SELECT count(*) FROM results WHERE judged_by = 'bea'"), 2);
  EXPECT_EQ(f.count("SELECT count(*) FROM trial_results WHERE offset_x_mm = 0 AND outcome = "
                    "'failure' AND failure_reason = 'slid_out' AND note = 'it turned in the hand'"),
            1);
  EXPECT_EQ(f.count("SELECT count(*) FROM trial_results WHERE offset_x_mm = 10 AND outcome = "
                    "'success' AND failure_reason IS NULL AND note IS NULL"),
            1);
  EXPECT_EQ(f.count("SELECT count(*) FROM trial_results WHERE first_contact_finger IS NOT NULL "
                    "AND lift_height_mm IS NULL"),
            2);
  // the operator's manual pull is the success's disturbance; a hand measures no grasp quality
  EXPECT_EQ(f.count("SELECT count(*) FROM trial_results WHERE offset_x_mm = 10 AND disturbance = "
                    "'manual' AND disturbance_passed = 1 AND pull_plus_x_n IS NULL"),
            1);
  EXPECT_EQ(f.count("SELECT count(*) FROM trial_results WHERE offset_x_mm = 0 AND disturbance IS "
                    "NULL AND disturbance_passed IS NULL"),
            1);
  EXPECT_EQ(f.count("SELECT count(*) FROM trial_results WHERE grasp_epsilon IS NULL AND "
                    "grasp_volume IS NULL AND grasp_contacts IS NULL"),
            2);

  // summary and query show who judged
  const auto summary = run_graspctl({"summary", "--db", f.db.string()});
  ASSERT_EQ(summary.status, 0) << summary.err;
  EXPECT_NE(summary.out.find("judged by the operator: bea (2 trials)"), std::string::npos)
      << summary.out;
  const auto json = run_graspctl({"summary", "--db", f.db.string(), "--json"});
  EXPECT_EQ(nlohmann::json::parse(json.out)[0]["judged_by"]["bea"], 2);
  const auto query = run_graspctl({"query", "--db", f.db.string(), "outcome=failure"});
  ASSERT_EQ(query.status, 0) << query.err;
  EXPECT_NE(query.out.find("judged_by"), std::string::npos) << query.out;
  EXPECT_NE(query.out.find("it turned in the hand"), std::string::npos) << query.out;
}

TEST(HandCampaignCli, WithoutAnOperatorOptionTheCampaignsOperatorJudges) {
  Files f;
  const auto r =
      run_graspctl_with_operator(f.run_args(), {{kPlace, "\n"},
                                                {kOutcome, "s\n"},
                                                {kManual, "x\nl\n"},
                                                {kNote, "\n"},
                                                {kPlace, "\n"},
                                                {kOutcome, "e\nslipped off the table\n\n"}});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(f.count("SELECT count(*) FROM results WHERE judged_by = 'ana'"), 2);
  // an answer that is none of h, l and Enter is asked again; l: the grasp did not hold
  EXPECT_EQ(f.count("SELECT count(*) FROM results WHERE disturbance = 'manual' AND "
                    "disturbance_passed = 0"),
            1);
  EXPECT_EQ(f.count("SELECT count(*) FROM results WHERE outcome = 'error' AND failure_reason = "
                    "'slipped off the table'"),
            1);
}

TEST(HandCampaignCli, AStopStoresNothingAndTheSameCommandResumes) {
  Files f;
  // q at the first prompt: nothing runs
  auto r = run_graspctl_with_operator(f.run_args(), {{kPlace, "q\n"}});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("stopped by the operator: 2 of 2 trials remain"), std::string::npos)
      << r.err;
  EXPECT_EQ(f.count("SELECT count(*) FROM results"), 0);
  // the end of the input while the hand holds the first trial: that trial is not stored either
  r = run_graspctl_with_operator(f.run_args(), {{kPlace, "\n"}, {kOutcome, "\x04"}});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(f.count("SELECT count(*) FROM results"), 0);
  // resumed: both trials run now
  r = run_graspctl_with_operator(
      f.run_args(), {{kPlace, "\n"}, {kOutcome, "s\n\n\n"}, {kPlace, "\n"}, {kOutcome, "s\n\n\n"}});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("0 of 2 trials done, resuming"), std::string::npos) << r.err;
  EXPECT_EQ(f.count("SELECT count(*) FROM results WHERE outcome = 'success'"), 2);
}

TEST(HandCampaignCli, WithoutATerminalOrWithMoreWorkersItIsRefusedBeforeAnythingIsStored) {
  Files f;
  auto r = run_graspctl(f.run_args());  // stdin is /dev/null
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("needs a terminal on stdin"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(f.db));
  r = run_graspctl_on_terminal(f.run_args({"--jobs", "2"}), "\x04");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("one hand, which runs one trial at a time"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(f.db));
  // a real hand's interface that is not there
  std::string plan = kPlan;
  plan.replace(plan.find("\"emulator\""), 10, "\"can:nosuchcan7\"");
  std::ofstream(f.plan) << plan;
  r = run_graspctl_on_terminal(f.run_args(), "\x04");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nosuchcan7"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(f.db));
}

}  // namespace
}  // namespace graspctl
