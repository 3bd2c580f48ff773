// SIGKILL at random (seeded) moments, through the binary on a real database file: 20 kills in a
// row during a small campaign, during its schema migration and during an export, each followed by
// a look at the file (PRAGMA integrity_check, at most one result per planned trial, every stored
// row as an uninterrupted run stores it, times aside) and a resume, which ends the campaign
// exactly as the uninterrupted run did.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "storage/schema.hpp"
#include "tests/reliability/child.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

constexpr int kKills = 20;

// every stored row equals the reference's at its position, and no trial has two results
void expect_stored_rows_match(const std::vector<std::string>& rows,
                              const std::vector<std::string>& reference, int& stored) {
  ASSERT_EQ(rows.size(), reference.size());
  stored = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const char count = rows[i].back();
    ASSERT_TRUE(count == '0' || count == '1') << "trial at position " << i << ": " << rows[i];
    if (count == '1') {
      ++stored;
      EXPECT_EQ(rows[i], reference[i]) << "position " << i;
    }
  }
}

void sleep_for(double seconds) {
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

// one campaign file and an uninterrupted run of it, shared by the tests of this file
class Crash : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    std::ofstream(plan()) << short_campaign("crash", 5, 4);
    const Timed t =
        run_with_deadline({"campaign", "run", plan(), "--db", reference(), "--jobs", "2"});
    ASSERT_EQ(t.status, 0) << t.err;
    reference_seconds_ = t.seconds;
    reference_rows_ = result_rows(reference());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string plan() { return (*dir_ / "crash.toml").string(); }
  static std::string reference() { return (*dir_ / "reference.db").string(); }
  std::vector<std::string> run_args(const std::string& db) const {
    return {"campaign", "run", plan(), "--db", db, "--jobs", "2"};
  }

  static TempDir* dir_;
  static double reference_seconds_;
  static std::vector<std::string> reference_rows_;
  TempDir here_;
};

TempDir* Crash::dir_ = nullptr;
double Crash::reference_seconds_ = 0.0;
std::vector<std::string> Crash::reference_rows_;

TEST_F(Crash, TwentyKillsDuringACampaignLoseAndDuplicateNothing) {
  ASSERT_EQ(reference_rows_.size(), 40U);
  const std::string db = (here_ / "killed.db").string();
  // how long a run takes to start (a run with nothing to do) and a trial takes on a worker, here
  // and now: the kills land anywhere from the start (the plan being stored) to two trials in
  const Timed idle = run_with_deadline(run_args(reference()));
  ASSERT_EQ(idle.status, 0) << idle.err;
  const double trial_s = 2.0 * reference_seconds_ / 40.0;
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> moment(0.0, idle.seconds + 2.0 * trial_s);
  int kills = 0;
  int stored = 0;
  std::vector<int> progress;
  while (kills < kKills) {
    Child run(run_args(db));
    sleep_for(moment(rng));
    run.signal(SIGKILL);
    const std::optional<int> status = run.wait(std::chrono::seconds(30));
    ASSERT_TRUE(status.has_value());
    ASSERT_EQ(*status, 128 + SIGKILL) << "the campaign ended before kill " << kills + 1 << "\n"
                                      << run.err();
    ++kills;
    if (!std::filesystem::exists(db)) continue;  // killed before the file was made
    ASSERT_EQ(integrity(db), "ok") << "after kill " << kills;
    // killed after SQLite made the file and before the schema's transaction committed: an empty
    // database, which the next run fills
    if (count_of(db, "SELECT count(*) FROM sqlite_master") == 0) continue;
    ASSERT_NO_FATAL_FAILURE(expect_stored_rows_match(result_rows(db), reference_rows_, stored));
    progress.push_back(stored);
  }
  ASSERT_LT(stored, 40) << "every kill must land before the campaign ends";
  const Timed resume = run_with_deadline(run_args(db));
  ASSERT_EQ(resume.status, 0) << resume.err;
  EXPECT_NE(resume.err.find(fmt::format("{} of 40 trials done, resuming", stored)),
            std::string::npos)
      << resume.err;
  EXPECT_EQ(result_rows(db), reference_rows_);
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(runners_and_claims(db), std::make_pair(0LL, 0LL));
  // the figures go to the test report (--gtest_output=xml), not to the console
  RecordProperty("kills", kills);
  RecordProperty("kill_window_seconds", fmt::format("{:.2f}", idle.seconds + 2.0 * trial_s));
  RecordProperty("results_after_each_kill", fmt::format("{}", fmt::join(progress, " ")));
  RecordProperty("reference_seconds", fmt::format("{:.1f}", reference_seconds_));
  RecordProperty("resume_seconds", fmt::format("{:.1f}", resume.seconds));
}

// the reference file as a graspctl of schema version 6 left it: version 7 only added the engine
// to trials (a version 6 file has none; its simulated trials get 'ode') and showed it in the
// view, whose version 6 text is the one version 6 created
void make_version6(const std::filesystem::path& db) {
  std::string sql = "DROP VIEW trial_results; ALTER TABLE trials DROP COLUMN engine;";
  const std::string_view v6 = schema::migration(6);
  sql += std::string(v6.substr(v6.find("CREATE VIEW")));
  sql += " PRAGMA user_version = 6;";
  sql_exec(db, sql);
}

TEST_F(Crash, TwentyKillsDuringTheSchemaMigrationLeaveOneVersionOrTheOther) {
  const std::filesystem::path db = here_ / "old.db";
  std::filesystem::copy_file(reference(), db);
  ASSERT_NO_FATAL_FAILURE(make_version6(db));
  // how long a run that only migrates (every trial is done) takes
  double migrating_run_s = 0.0;
  {
    const std::filesystem::path probe = here_ / "probe.db";
    std::filesystem::copy_file(db, probe);
    const Timed t = run_with_deadline(run_args(probe.string()));
    ASSERT_EQ(t.status, 0) << t.err;
    EXPECT_EQ(count_of(probe, "PRAGMA user_version"), 7);
    migrating_run_s = t.seconds;
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> moment(0.0, 1.2 * migrating_run_s);
  int migrated_before = 0;
  for (int kill = 1; kill <= kKills; ++kill) {
    Child run(run_args(db.string()));
    // the migration comes after the campaign file is read and its grasps planned: the kills
    // fall from the start to a little past the end of a run that only migrates
    sleep_for(moment(rng));
    run.signal(SIGKILL);
    ASSERT_TRUE(run.wait(std::chrono::seconds(30)).has_value());
    ASSERT_EQ(integrity(db), "ok") << "after kill " << kill;
    const long long version = count_of(db, "PRAGMA user_version");
    const long long columns =
        count_of(db, "SELECT count(*) FROM pragma_table_info('trials') WHERE name = 'engine'");
    ASSERT_TRUE((version == 6 && columns == 0) || (version == 7 && columns == 1))
        << "version " << version << " with " << columns << " engine columns, kill " << kill;
    if (version == 7) {
      // the migration and its update of every trial are one: none is left without its engine
      ASSERT_EQ(count_of(db, "SELECT count(*) FROM trials WHERE engine IS NOT 'ode'"), 0)
          << "kill " << kill;
      ++migrated_before;
      // migrated: make it old again, so that the next kill meets a migration too
      ASSERT_NO_FATAL_FAILURE(make_version6(db));
    }
    EXPECT_EQ(result_rows(db), reference_rows_) << "after kill " << kill;
  }
  const Timed resume = run_with_deadline(run_args(db.string()));
  ASSERT_EQ(resume.status, 0) << resume.err;
  EXPECT_EQ(count_of(db, "PRAGMA user_version"), 7);
  EXPECT_EQ(result_rows(db), reference_rows_);
  RecordProperty("migrating_run_seconds", fmt::format("{:.2f}", migrating_run_s));
  RecordProperty("kills_after_the_migration", migrated_before);
  RecordProperty("kills_before_the_migration", kKills - migrated_before);
}

TEST_F(Crash, TwentyKillsDuringAnExportLeaveTheDatabaseAndTheOutputWhole) {
  const std::filesystem::path db = here_ / "export.db";
  std::filesystem::copy_file(reference(), db);
  const std::string database_bytes = read_file(db);
  const std::filesystem::path out = here_ / "out" / "crash.json";
  std::filesystem::create_directories(out.parent_path());
  const std::vector<std::string> args = {"export",     "json",  "--db",  db.string(),
                                         "--campaign", "crash", "--out", out.string()};
  const Timed whole = run_with_deadline(args);
  ASSERT_EQ(whole.status, 0) << whole.err;
  const std::string expected = read_file(out);
  ASSERT_FALSE(expected.empty());
  std::filesystem::remove(out);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> moment(0.0, whole.seconds);
  int complete = 0;
  for (int kill = 1; kill <= kKills; ++kill) {
    Child run(args);
    sleep_for(moment(rng));
    run.signal(SIGKILL);
    ASSERT_TRUE(run.wait(std::chrono::seconds(30)).has_value());
    EXPECT_EQ(read_file(db), database_bytes) << "kill " << kill;
    EXPECT_EQ(integrity(db), "ok");
    if (std::filesystem::exists(out)) {
      EXPECT_EQ(read_file(out), expected) << "kill " << kill;
      ++complete;
      std::filesystem::remove(out);
    }
    // a temporary file left by a kill is the only other file; it is never the output
    for (const auto& e : std::filesystem::directory_iterator(out.parent_path()))
      std::filesystem::remove(e.path());
  }
  RecordProperty("export_seconds", fmt::format("{:.2f}", whole.seconds));
  RecordProperty("kills_that_left_the_whole_output", complete);
  RecordProperty("kills_that_left_no_output", kKills - complete);
}

}  // namespace
}  // namespace graspctl::test
