// The campaign commands through the real graspctl binary on real database files: a campaign
// killed with SIGKILL and resumed stores every planned trial exactly once; a second process
// queries while a campaign writes; the summary of a database with known outcomes matches values
// computed here; bad input exits with status 2 and changes no file.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"
#include "trials/campaign.hpp"

namespace graspctl::test {
namespace {

// eight short trials: two offsets, two repetitions, both strategies
const std::string kTiny = eight_trial_campaign("tiny", "kill and resume");

// Starts graspctl with the arguments in the background, stdout to /dev/null and stderr into the
// file err (empty: /dev/null); -1 when it cannot start. The caller waits for it.
pid_t start_graspctl(const std::vector<std::string>& args, const std::filesystem::path& err = {}) {
  std::vector<std::string> all{GRASPCTL_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  if (err.empty())
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  else
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

std::int64_t count_of(const std::filesystem::path& db, const std::string& sql) {
  Database d = Database::open(db, Database::Mode::kReadOnly);
  return d.scalar_int(sql).value_or(-1);
}

TEST(CampaignCli, KilledCampaignResumesWithEveryTrialStoredOnce) {
  TempDir dir;
  const auto file = dir / "tiny.toml";
  std::ofstream(file) << kTiny;
  const auto db = dir / "tiny.db";
  const std::string db_s = db.string();
  const std::string file_s = file.string();

  // first run, in the background, killed with SIGKILL once two trials are stored
  const pid_t pid = start_graspctl({"campaign", "run", file_s, "--db", db_s, "--jobs", "2"});
  ASSERT_GT(pid, 0);

  // meanwhile a second process queries the database: never "database is locked"
  int queries = 0;
  std::int64_t stored = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (stored < 2 && std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(db)) {
      const ProcessResult q = run_graspctl(
          {"query", "--db", db_s, "--sql", "SELECT count(*) AS n FROM results", "--json"});
      if (q.status == 0) {
        ++queries;
        stored = nlohmann::json::parse(q.out)[0]["n"].get<std::int64_t>();
      } else {
        // the only acceptable failure: the plan is not stored yet
        EXPECT_EQ(q.err.find("locked"), std::string::npos) << q.err;
        EXPECT_EQ(q.err.find("busy"), std::string::npos) << q.err;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_GE(stored, 2) << "the campaign stored no trials in time";
  EXPECT_GE(queries, 1);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  ASSERT_TRUE(WIFSIGNALED(wstatus));
  const std::int64_t after_kill = count_of(db, "SELECT count(*) FROM results");
  EXPECT_GE(after_kill, 2);
  EXPECT_LT(after_kill, 8);

  // resume: the same command finishes the rest
  const ProcessResult resumed =
      run_graspctl({"campaign", "run", file_s, "--db", db_s, "--jobs", "2"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(fmt::format("{} of 8 trials done, resuming", after_kill)),
            std::string::npos)
      << resumed.err;
  EXPECT_NE(resumed.out.find("all 8 trials done"), std::string::npos) << resumed.out;
  // not a terminal: plain progress lines, no carriage returns
  EXPECT_NE(resumed.err.find("progress: 8/8 trials"), std::string::npos) << resumed.err;
  EXPECT_EQ(resumed.err.find('\r'), std::string::npos);

  EXPECT_EQ(count_of(db, "SELECT count(*) FROM trials"), 8);
  EXPECT_EQ(count_of(db, "SELECT count(*) FROM results"), 8);
  EXPECT_EQ(count_of(db, "SELECT count(DISTINCT trial_id) FROM results"), 8);
  EXPECT_EQ(count_of(db,
                     "SELECT count(*) FROM trials t WHERE (SELECT count(*) FROM results r "
                     "WHERE r.trial_id = t.id) != 1"),
            0);
  EXPECT_EQ(count_of(db,
                     "SELECT count(*) FROM trial_results WHERE outcome IN ('success', "
                     "'failure', 'error') AND finished_at IS NOT NULL"),
            8);
  EXPECT_EQ(count_of(db, "PRAGMA user_version"), kSchemaVersion);

  // a third run has nothing left to do and stores nothing twice
  const ProcessResult again = run_graspctl({"campaign", "run", file_s, "--db", db_s});
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("ran 0 trials"), std::string::npos) << again.err;
  EXPECT_EQ(count_of(db, "SELECT count(*) FROM results"), 8);

  // list, show, query filters and exports read the same rows
  const ProcessResult list = run_graspctl({"campaign", "list", "--db", db_s});
  EXPECT_EQ(list.status, 0) << list.err;
  EXPECT_NE(list.out.find("tiny"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("8/8"), std::string::npos) << list.out;
  const ProcessResult show = run_graspctl({"campaign", "show", "tiny", "--db", db_s});
  EXPECT_EQ(show.status, 0) << show.err;
  EXPECT_NE(show.out.find("8 of 8 trials done"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("exact McNemar p = "), std::string::npos) << show.out;
  const ProcessResult q = run_graspctl({"query", "--db", db_s, "--campaign", "tiny",
                                        "strategy=adaptive", "offset_x_mm=10", "--csv"});
  EXPECT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(std::count(q.out.begin(), q.out.end(), '\n'), 3) << q.out;  // header and 2 rows
  const auto csv = dir / "tiny.csv";
  const ProcessResult ex =
      run_graspctl({"export", "csv", "--db", db_s, "--campaign", "tiny", "--out", csv.string()});
  EXPECT_EQ(ex.status, 0) << ex.err;
  const std::string text = read_file(csv);
  EXPECT_EQ(text.rfind("campaign,revision,label,", 0), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 9);
  const auto json = dir / "tiny.json";
  EXPECT_EQ(
      run_graspctl({"export", "json", "--db", db_s, "--campaign", "tiny", "--out", json.string()})
          .status,
      0);
  EXPECT_EQ(nlohmann::json::parse(read_file(json)).size(), 8u);
  // no temporary file of the exports is left in the folder
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

bool has_wal_files(const std::filesystem::path& db) {
  return std::filesystem::exists(db.string() + "-wal") ||
         std::filesystem::exists(db.string() + "-shm");
}

TEST(CampaignCli, CommandsThatEndNormallyLeaveNoWalFiles) {
  TempDir dir;
  // four trials: the tiny campaign with one repetition
  std::string four = kTiny;
  four.replace(four.find("repetitions = 2"), 15, "repetitions = 1");
  const auto file = dir / "four.toml";
  std::ofstream(file) << four;
  const auto db = dir / "four.db";
  const std::string db_s = db.string();
  const ProcessResult run =
      run_graspctl({"campaign", "run", file.string(), "--db", db_s, "--jobs", "2"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("all 4 trials done"), std::string::npos) << run.out;
  EXPECT_FALSE(has_wal_files(db)) << "after campaign run";
  // every trial is in the file itself (checked without a connection that could repair it)
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(raw,
                                 "SELECT (SELECT count(*) FROM trials), (SELECT count(*) FROM "
                                 "results), (SELECT count(DISTINCT trial_id) FROM results)",
                                 -1, &s, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
    EXPECT_EQ(sqlite3_column_int(s, 0), 4);
    EXPECT_EQ(sqlite3_column_int(s, 1), 4);
    EXPECT_EQ(sqlite3_column_int(s, 2), 4);
    sqlite3_finalize(s);
    sqlite3_close(raw);
  }
  // (that read-only connection left the log behind; the next graspctl command removes it)
  const std::vector<std::vector<std::string>> reads = {
      {"summary", "--db", db_s},
      {"summary", "--db", db_s, "--json"},
      {"query", "--db", db_s, "--campaign", "tiny", "strategy=adaptive"},
      {"query", "--db", db_s, "--sql", "SELECT count(*) FROM results"},
      {"export", "csv", "--db", db_s, "--campaign", "tiny", "--out", (dir / "four.csv").string()},
      {"export", "json", "--db", db_s, "--campaign", "tiny", "--out", (dir / "four.json").string()},
      {"campaign", "list", "--db", db_s},
      {"campaign", "show", "tiny", "--db", db_s},
      {"campaign", "run", file.string(), "--db", db_s},  // nothing left to do
  };
  for (const auto& args : reads) {
    const ProcessResult r = run_graspctl(args);
    EXPECT_EQ(r.status, 0) << args[0] << " " << args[1] << ": " << r.err;
    EXPECT_FALSE(has_wal_files(db)) << "after " << args[0] << " " << args[1];
  }
  // what a database holds cannot reach the terminal as control characters
  const ProcessResult escaped =
      run_graspctl({"query", "--db", db_s, "--sql",
                    "SELECT char(27) || '[2J' AS screen, x'00ff9b41' AS blob, 'grün' AS word"});
  ASSERT_EQ(escaped.status, 0) << escaped.err;
  EXPECT_EQ(escaped.out.find('\x1b'), std::string::npos) << escaped.out;
  EXPECT_NE(escaped.out.find("\\x1b[2J"), std::string::npos) << escaped.out;
  EXPECT_NE(escaped.out.find("\\x00\\xff\\x9bA"), std::string::npos) << escaped.out;
  EXPECT_NE(escaped.out.find("grün"), std::string::npos) << escaped.out;
  // a refused command leaves none either
  const ProcessResult refused =
      run_graspctl({"query", "--db", db_s, "--sql", "DELETE FROM trials"});
  EXPECT_EQ(refused.status, 2);
  EXPECT_FALSE(has_wal_files(db)) << "after a refused query";
  // a resumed campaign: one result taken away, run again
  {
    Database d = Database::open(db, Database::Mode::kReadWrite);
    d.exec("DELETE FROM results WHERE trial_id = (SELECT max(trial_id) FROM results)");
  }
  EXPECT_FALSE(has_wal_files(db));
  const ProcessResult resumed =
      run_graspctl({"campaign", "run", file.string(), "--db", db_s, "--jobs", "2"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("3 of 4 trials done, resuming"), std::string::npos) << resumed.err;
  EXPECT_FALSE(has_wal_files(db)) << "after the resumed campaign run";
  EXPECT_EQ(count_of(db, "SELECT count(*) FROM results"), 4);
  EXPECT_FALSE(has_wal_files(db));
}

TEST(CampaignCli, CtrlCStopsAfterTheTrialsInProgress) {
  TempDir dir;
  const auto file = dir / "tiny.toml";
  std::ofstream(file) << kTiny;
  const auto db = dir / "tiny.db";
  const auto log = dir / "err.txt";
  const pid_t pid =
      start_graspctl({"campaign", "run", file.string(), "--db", db.string(), "--jobs", "2"}, log);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::int64_t stored = 0;
  while (stored < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (std::filesystem::exists(db) && read_file(log).find("stored the plan") != std::string::npos)
      stored = count_of(db, "SELECT count(*) FROM results");
  }
  ASSERT_GE(stored, 1);
  // freeze the run, so that the count is exact at the moment of the signal (on a busy machine a
  // trial can finish between a count and a signal sent right after it)
  ASSERT_EQ(kill(pid, SIGSTOP), 0);
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, WUNTRACED), pid);
  ASSERT_TRUE(WIFSTOPPED(wstatus));
  stored = count_of(db, "SELECT count(*) FROM results");
  ASSERT_EQ(kill(pid, SIGINT), 0);
  ASSERT_EQ(kill(pid, SIGCONT), 0);
  waitpid(pid, &wstatus, 0);
  ASSERT_TRUE(WIFEXITED(wstatus)) << "killed by the signal instead of stopping";
  EXPECT_EQ(WEXITSTATUS(wstatus), 130);
  const std::string err = read_file(log);
  EXPECT_NE(err.find("stopped: "), std::string::npos) << err;
  EXPECT_NE(err.find("run the same command again to resume"), std::string::npos) << err;
  // the trials in progress were finished and stored, nothing more started
  const std::int64_t after = count_of(db, "SELECT count(*) FROM results");
  EXPECT_GE(after, stored);
  EXPECT_LE(after, stored + 2);
  EXPECT_LT(after, 8);
  EXPECT_EQ(count_of(db, "SELECT count(DISTINCT trial_id) FROM results"), after);
}

// a database with chosen outcomes on a 3 x 1 grid, written through the storage layer
TEST(CampaignCli, SummaryMatchesHandComputedStatistics) {
  TempDir dir;
  const auto db = dir / "known.db";
  test::CampaignFile file;
  file.name = "known";
  file.repetitions = 10;
  file.x_mm = {-5.0, 5.0};
  file.step_mm = 5.0;
  const Campaign c = Campaign::from_toml(file.toml(), "known.toml");
  {
    Database d = Database::open(db, Database::Mode::kCreate);
    TrialStore store(d);
    const CampaignInfo info = store.create_campaign(c.info(1), c.expand());
    // adaptive: 10/10 at every offset; non-adaptive: 10/10 at 0, 3/10 at -5, 6/10 at +5
    for (const PlannedTrial& t : store.planned_trials(info.id, true)) {
      bool ok = true;
      if (t.strategy == "non_adaptive" && t.offset_x_mm < 0) ok = t.repetition < 3;
      if (t.strategy == "non_adaptive" && t.offset_x_mm > 0) ok = t.repetition < 6;
      StoredResult r;
      r.outcome = ok ? "success" : "failure";
      store.store_result(t.id, r);
    }
  }
  const ProcessResult r = run_graspctl({"summary", "--db", db.string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)[0];
  EXPECT_EQ(j["adaptive"]["successes"], 30);
  EXPECT_EQ(j["non_adaptive"]["successes"], 19);
  // Wilson 95% of 19/30 from the textbook formula
  const double n = 30, p = 19 / n, z = 1.959963984540054;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n);
  EXPECT_NEAR(j["non_adaptive"]["ci95"][0].get<double>(), centre - half, 1e-9);
  EXPECT_NEAR(j["non_adaptive"]["ci95"][1].get<double>(), centre + half, 1e-9);
  // exact McNemar: b = 11 discordant pairs for adaptive, c = 0: p = 2 / 2^11
  EXPECT_EQ(j["paired"]["adaptive_only"], 11);
  EXPECT_EQ(j["paired"]["non_adaptive_only"], 0);
  EXPECT_NEAR(j["paired"]["mcnemar_p"].get<double>(), 2.0 / 2048.0, 1e-15);
  // areas: adaptive covers 3 cells, non-adaptive 2 (3/10 is below 50%), each 25 mm^2
  const auto& s = j["settings"][0];
  EXPECT_EQ(s["area"]["adaptive_mm2"], 75.0);
  EXPECT_EQ(s["area"]["non_adaptive_mm2"], 50.0);
  EXPECT_NEAR(s["area"]["increase_percent"].get<double>(), 50.0, 1e-12);
  EXPECT_EQ(s["tolerated_adaptive"]["minus_x_mm"], 5.0);
  EXPECT_EQ(s["tolerated_non_adaptive"]["plus_x_mm"], 5.0);
  EXPECT_EQ(s["tolerated_non_adaptive"]["minus_x_mm"], 0.0);
  EXPECT_TRUE(s["tolerated_non_adaptive"]["plus_y_mm"] == 0.0);
  // the sentence in the paper's manner
  const ProcessResult text = run_graspctl({"summary", "--db", db.string(), "--campaign", "known"});
  EXPECT_NE(text.out.find("adaptive 30/30 (100.0%, 95% CI 88.6-100.0%) versus non-adaptive 19/30 "
                          "(63.3%"),
            std::string::npos)
      << text.out;
  const ProcessResult csv = run_graspctl({"summary", "--db", db.string(), "--csv"});
  EXPECT_NE(csv.out.find("known,1,glue_stick,2,top,adaptive,30,30,0,30,1.000000,"),
            std::string::npos)
      << csv.out;
}

TEST(CampaignCli, BadInputExitsWithStatus2AndChangesNoFile) {
  TempDir dir;
  const auto db = dir / "never.db";
  const std::string db_s = db.string();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  std::string unknown_key = kTiny;
  unknown_key.replace(unknown_key.find("seed = 3"), 8, "sed = 3");
  std::string empty_grid = kTiny;
  empty_grid.replace(empty_grid.find("x_mm = [0, 10]"), 14, "x_mm = [10, 0]");
  std::string unknown_object = kTiny;
  unknown_object.replace(unknown_object.find("glue_stick"), 10, "teapot");
  std::string far = kTiny;
  far.replace(far.find("x_mm = [0, 10]"), 14, "x_mm = [0, 90]");
  std::string bad_param = kTiny + std::string("[controller]\nno_such_gain = 1.0\n");
  // the second grasp cannot be planned: refused before the first one's trials run
  std::string unplannable = kTiny;
  const std::string one_grasp = "objects = [\"glue_stick\"]\nforms = [2]\napproaches = [\"top\"]\n";
  unplannable.erase(unplannable.find(one_grasp), one_grasp.size());
  unplannable.insert(unplannable.find("[grid]"),
                     "[[grasps]]\nobject = \"glue_stick\"\nforms = [2]\napproaches = [\"top\"]\n"
                     "[[grasps]]\nobject = \"banana\"\nforms = [5]\napproaches = [\"top\"]\n");
  std::filesystem::create_directory(dir / "folder.toml");
  ASSERT_EQ(::mkfifo((dir / "fifo.toml").c_str(), 0600), 0);
  std::ofstream(dir / "huge.toml") << std::string((4U << 20U) + 1, '#');
  const std::vector<Case> cases = {
      {{"campaign", "run", write("a.toml", unknown_key), "--db", db_s}, "a.toml:7:1: sed"},
      {{"campaign", "run", write("b.toml", empty_grid), "--db", db_s}, "grid is empty"},
      {{"campaign", "run", write("c.toml", "name = \"x\"\nrepetitions = [\n"), "--db", db_s},
       "c.toml:2:"},
      {{"campaign", "run", write("d.toml", unknown_object), "--db", db_s}, "teapot"},
      {{"campaign", "run", write("e.toml", far), "--db", db_s}, "reach"},
      {{"campaign", "run", write("f.toml", bad_param), "--db", db_s}, "no_such_gain"},
      {{"campaign", "run", write("g.toml", unplannable), "--db", db_s},
       "the banana 5-finger top grasp cannot be planned: grasp plan: form 5"},
      {{"campaign", "run", (dir / "missing.toml").string(), "--db", db_s}, "no such file"},
      // not files to read: never opened (a FIFO would block), never read to the end
      {{"campaign", "run", (dir / "folder.toml").string(), "--db", db_s},
       "folder.toml: is a folder, not a file"},
      {{"campaign", "run", (dir / "fifo.toml").string(), "--db", db_s}, "not a regular file"},
      {{"campaign", "run", "/dev/zero", "--db", db_s}, "/dev/zero: is not a regular file"},
      {{"campaign", "run", (dir / "huge.toml").string(), "--db", db_s}, "more than the 4 MiB"},
      {{"hand-model", "--file", "/dev/zero"}, "hand model /dev/zero: is not a regular file"},
      {{"hand-model", "--file", (dir / "folder.toml").string()}, "is a folder"},
      {{"trial", "--objects", "/dev/zero"}, "object catalogue /dev/zero: is not a regular file"},
      {{"trial", "--objects", (dir / "fifo.toml").string()}, "not a regular file"},
      {{"campaign", "run", "--preset", "no-such", "--db", db_s}, "presets: demo"},
      {{"campaign", "run", "--db", db_s}, "--preset"},
      {{"campaign", "run", "--preset", "demo", "--jobs", "-1", "--db", db_s}, "--jobs"},
      {{"campaign", "list", "--db", db_s}, "no such file"},
      {{"campaign", "show", "x", "--db", db_s}, "no such file"},
      {{"summary", "--db", db_s}, "no such file"},
      {{"query", "--db", db_s}, "no such file"},
      {{"export", "csv", "--campaign", "x", "--out", (dir / "x.csv").string(), "--db", db_s},
       "no such file"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = run_graspctl(c.args, dir.path());
    EXPECT_EQ(r.status, 2) << c.args[0] << " " << c.args[1] << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.expect << " in: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(std::filesystem::exists(db)) << "after " << c.args[1] << " " << c.args[2];
    EXPECT_FALSE(std::filesystem::exists(dir / "x.csv"));
  }
  // without --db, GRASPCTL_DB names the database, else graspctl.db in the working directory
  const ProcessResult env = run_graspctl({"summary"}, dir.path(), {"GRASPCTL_DB=" + db_s});
  EXPECT_EQ(env.status, 2);
  EXPECT_NE(env.err.find(db_s), std::string::npos) << env.err;
  const ProcessResult cwd = run_graspctl({"summary"}, dir.path(), {"GRASPCTL_DB="});
  EXPECT_NE(cwd.err.find("graspctl.db"), std::string::npos) << cwd.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "graspctl.db"));
}

TEST(CampaignCli, NoOutputReplacesTheDatabaseOrAnotherFileOfTheCommand) {
  TempDir dir;
  const auto db = dir / "t.db";
  const Campaign c = Campaign::from_toml(kTiny, "tiny.toml");
  {
    Database d = Database::open(db, Database::Mode::kCreate);
    TrialStore store(d);
    const CampaignInfo info = store.create_campaign(c.info(1), c.expand());
    for (const PlannedTrial& t : store.planned_trials(info.id, true)) {
      StoredResult r;
      r.outcome = t.repetition == 0 ? "success" : "failure";
      store.store_result(t.id, r);
    }
  }
  const std::string db_s = db.string();
  const std::string before = read_file(db);
  std::filesystem::create_symlink(db, dir / "link.db");
  std::filesystem::create_hard_link(db, dir / "hard.db");
  std::filesystem::create_directory(dir / "sub");
  const std::string hand = (dir / "hand.toml").string();
  std::filesystem::copy_file(
      std::filesystem::path(GRASPCTL_SOURCE_DIR) / "data/hands/dlr_hit2.toml", hand);
  const std::string hand_before = read_file(hand);
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const auto exports = [&](const std::string& out, const std::string& expect) {
    std::vector<Case> v;
    for (const char* format : {"csv", "json"})
      v.push_back({{"export", format, "--db", db_s, "--campaign", "tiny", "--out", out}, expect});
    for (const char* format : {"map", "panel"})
      v.push_back({{"export", format, "--db", db_s, "--campaign", "tiny", "--out", out}, expect});
    return v;
  };
  std::vector<Case> cases;
  const std::string db_itself = "that is the database " + db_s;
  for (const std::string& out : {db_s, (dir / "sub" / ".." / "t.db").string(),
                                 (dir / "link.db").string(), (dir / "hard.db").string()}) {
    for (Case& k : exports(out, db_itself))
      cases.push_back(std::move(k));
  }
  for (const char* suffix : {"-wal", "-shm", "-journal"}) {
    for (Case& k : exports(db_s + suffix, fmt::format("the {} file that SQLite keeps beside the "
                                                      "database {}",
                                                      suffix, db_s)))
      cases.push_back(std::move(k));
  }
  // relative to the working directory
  cases.push_back({{"export", "csv", "--db", "t.db", "--campaign", "tiny", "--out", "./t.db"},
                   "that is the database t.db"});
  // the database named by GRASPCTL_DB alone is protected as well (run in the folder: t.db)
  cases.push_back({{"export", "json", "--campaign", "tiny", "--out", "t.db"}, "the database"});
  cases.push_back({{"trial", "--hand", hand, "--trace", hand}, "that is the hand model (--hand)"});
  cases.push_back(
      {{"trial", "--snapshot", (dir / "a.png").string(), "--plot", (dir / "a.png").string()},
       "also the file of --plot; writing both would lose one"});
  cases.push_back({{"console", "--db", db_s, "--log", (dir / "link.db").string()},
                   "--log " + (dir / "link.db").string() + ": that is the database"});
  for (const Case& k : cases) {
    const ProcessResult r = run_graspctl(k.args, dir.path(), {"GRASPCTL_DB=t.db"});
    const std::string what = fmt::format("{}", fmt::join(k.args, " "));
    EXPECT_EQ(r.status, 2) << what << ": " << r.err;
    EXPECT_NE(r.err.find(k.expect), std::string::npos) << what << ": " << r.err;
    EXPECT_NE(r.err.find("Choose another file"), std::string::npos) << what << ": " << r.err;
  }
  EXPECT_EQ(read_file(db), before);
  EXPECT_EQ(read_file(hand), hand_before);
  for (const char* suffix : {"-wal", "-shm", "-journal"})
    EXPECT_FALSE(std::filesystem::exists(db_s + suffix)) << suffix;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png"));
  EXPECT_EQ(count_of(db, "SELECT count(*) FROM results"), 8);
  // an output beside the database is fine
  const ProcessResult ok = run_graspctl(
      {"export", "csv", "--db", db_s, "--campaign", "tiny", "--out", (dir / "t.csv").string()});
  EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST(CampaignCli, ForeignAndNewerFilesAreRefusedUntouched) {
  TempDir dir;
  const auto text = dir / "notes.db";
  std::ofstream(text) << "not a database";
  const auto newer = dir / "newer.db";
  {
    Database d = Database::open(newer, Database::Mode::kCreate);
    d.exec("PRAGMA user_version = 99");
  }
  const std::string newer_before = read_file(newer);
  const auto good = dir / "good.db";
  {
    Database d = Database::open(good, Database::Mode::kCreate);
    const Campaign c = Campaign::from_toml(kTiny, "tiny.toml");
    TrialStore(d).create_campaign(c.info(1), c.expand());
  }
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"query", "--db", text.string()}, "not a graspctl database"},
      {{"campaign", "run", "--preset", "demo", "--db", text.string()}, "not a graspctl database"},
      {{"summary", "--db", newer.string()}, "newer"},
      {{"campaign", "run", "--preset", "demo", "--db", newer.string()}, "newer"},
      {{"campaign", "show", "nope", "--db", good.string()},
       "no campaign 'nope' (campaigns stored: tiny)"},
      {{"summary", "--campaign", "nope", "--db", good.string()}, "no campaign 'nope'"},
      {{"query", "--db", good.string(), "colour=red"}, "no column 'colour'"},
      {{"query", "--db", good.string(), "outcome"}, "expected column=value"},
      {{"query", "--db", good.string(), "--sql", "DELETE FROM trials"},
       "only statements that read"},
      {{"query", "--db", good.string(), "--sql", "SELEKT"}, "syntax error"},
      {{"query", "--db", good.string(), "--sql", "SELECT 1; DELETE FROM results"},
       "more than one statement"},
      {{"query", "--db", good.string(), "--sql", ""}, "--sql is empty"},
      {{"query", "--db", good.string(), "--sql", " ; "}, "--sql is empty"},
      // values that used to be read silently: an empty name, a negative or too large number
      {{"summary", "--db", good.string(), "--campaign", ""}, "expected a campaign name"},
      {{"query", "--db", good.string(), "--campaign", ""}, "expected a campaign name"},
      {{"export", "json", "--db", good.string(), "--campaign", "", "--out",
        (dir / "e.json").string()},
       "expected a campaign name"},
      {{"campaign", "show", "tiny", "--revision", "-1", "--db", good.string()},
       "expected a whole number from 1"},
      {{"campaign", "show", "tiny", "--revision", "0", "--db", good.string()},
       "expected a whole number from 1"},
      {{"trial", "--seed", "-1"}, "expected a whole number from 0 to 9223372036854775807"},
      {{"trial", "--seed", "99999999999999999999999"}, "found '99999999999999999999999'"},
      {{"trial", "--seed", "9223372036854775808"}, "--seed"},
      {{"export", "csv", "--db", good.string(), "--campaign", "tiny", "--out",
        (dir / "no" / "such" / "x.csv").string()},
       "does not exist"},
  };
  for (const Case& c : cases) {
    const ProcessResult r = run_graspctl(c.args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.expect << " in: " << r.err;
  }
  EXPECT_EQ(read_file(text), "not a database");
  EXPECT_EQ(read_file(newer), newer_before);
  EXPECT_EQ(count_of(good, "SELECT count(*) FROM trials"), 8);
  EXPECT_FALSE(std::filesystem::exists(dir / "no"));
}

}  // namespace
}  // namespace graspctl::test
