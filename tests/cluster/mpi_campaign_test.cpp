// graspctl-mpi under mpirun against the local runner, through the real binaries on real database
// files: three ranks store the rows that graspctl campaign run stores with the same seed, and a
// worker rank killed half way loses no stored result, and the next run resumes to the same rows.
// They skip only when configure found no MPI (GRASPCTL_HAVE_MPI), saying so.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/reliability/child.hpp"
#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

// whether this test (and so graspctl-mpi) is built with AddressSanitizer
#if defined(__SANITIZE_ADDRESS__)
#define GRASPCTL_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRASPCTL_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef GRASPCTL_TEST_UNDER_ASAN
#define GRASPCTL_TEST_UNDER_ASAN 0
#endif

namespace graspctl::test {
namespace {

constexpr const char* kNoMpi =
    "MPI was not found when this build was configured (install libopenmpi-dev and openmpi-bin, "
    "then configure again): graspctl-mpi refuses to run, and there is no mpirun to test it with";

// Part of the demo preset: its seed and its 2- and 3-finger top grasps of the glue stick, on the
// row y = 0 from 0 to 30 mm (12 trials); extra lines go at the end.
std::string demo_part(const std::string& name, const std::string& extra = "") {
  return fmt::format(
      "name = \"{}\"\nbackend = \"sim\"\nseed = 2026\nrepetitions = 1\n"
      "strategies = [\"adaptive\", \"non_adaptive\"]\n\n[[grasps]]\nobject = \"glue_stick\"\n"
      "forms = [2, 3]\napproaches = [\"top\"]\n\n[grid]\nx_mm = [0, 30]\ny_mm = [0, 0]\n"
      "step_mm = 15\n{}",
      name, extra);
}

// mpirun and its options: as root, more ranks than cores. In a sanitizer build the ranks do not
// look for leaks: Open MPI keeps memory until exit in plugins it has unloaded by then, whose
// frames LeakSanitizer cannot name (so no suppression can match them); every other check stays.
std::vector<std::string> mpirun_with_options() {
  std::vector<std::string> argv{GRASPCTL_MPIEXEC, "--allow-run-as-root", "--oversubscribe"};
#if GRASPCTL_TEST_UNDER_ASAN
  const char* options = std::getenv("ASAN_OPTIONS");
  const bool some = options != nullptr && *options != '\0';
  argv.insert(argv.end(), {"-x", fmt::format("ASAN_OPTIONS={}{}detect_leaks=0", some ? options : "",
                                             some ? ":" : "")});
#endif
  return argv;
}

std::vector<std::string> mpirun(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> argv = mpirun_with_options();
  argv.insert(argv.end(), {"-n", std::to_string(ranks), GRASPCTL_MPI_BINARY});
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// mpirun in the background, its output in files; killed when it goes
class Job {
 public:
  Job(const std::vector<std::string>& argv, const std::filesystem::path& dir) : err_(dir / "err") {
    std::vector<char*> cargv;
    cargv.reserve(argv.size() + 1);
    for (const std::string& a : argv)
      cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, (dir / "out").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawnp(&pid_, cargv[0], &fa, nullptr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("cannot start " + argv.front());
  }
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;
  ~Job() {
    if (!status_) {
      ::kill(pid_, SIGKILL);
      wait(10.0);
    }
  }
  std::string err() const { return read_file(err_); }
  // the exit status (128 + signal), or nullopt after timeout_s
  std::optional<int> wait(double timeout_s) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!status_ && std::chrono::steady_clock::now() < until) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_)
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return status_;
  }

 private:
  std::filesystem::path err_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// the pid that rank 0 reports for a rank ("rank 1 on HOST (pid 1234): ..."), once it has
std::optional<long> rank_pid(const std::string& err, int rank) {
  std::smatch m;
  const std::regex line(fmt::format("rank {} on [^ ]+ \\(pid ([0-9]+)\\)", rank));
  if (!std::regex_search(err, m, line)) return std::nullopt;
  return std::stol(m[1]);
}

// each stored result's trial and time: a result stored again would have another time
std::vector<std::string> stored_times(const std::filesystem::path& db) {
  sqlite3* raw = nullptr;
  std::vector<std::string> out;
  if (sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(raw, 10000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(raw, "SELECT trial_id, finished_at FROM results ORDER BY trial_id", -1,
                           &s, nullptr) == SQLITE_OK) {
      while (sqlite3_step(s) == SQLITE_ROW)
        out.push_back(fmt::format("{} {}", sqlite3_column_int64(s, 0),
                                  reinterpret_cast<const char*>(sqlite3_column_text(s, 1))));
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(raw);
  return out;
}

// the trials per rank of the run's last report ("trials per rank 0:4 1:5 2:3")
std::vector<int> trials_per_rank(const std::string& err) {
  const std::size_t at = err.rfind("trials per rank ");
  std::vector<int> out;
  if (at == std::string::npos) return out;
  std::istringstream in(err.substr(at + 16, err.find('\n', at) - at - 16));
  std::string pair;
  while (in >> pair)
    out.push_back(std::stoi(pair.substr(pair.find(':') + 1)));
  return out;
}

class MpiCampaign : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!GRASPCTL_HAVE_MPI) GTEST_SKIP() << kNoMpi;
  }
  // the rows of the local runner for a campaign file
  std::vector<std::string> local_rows(const std::string& plan) {
    const std::string db = (dir_ / "local.db").string();
    const ProcessResult r = run_graspctl({"campaign", "run", plan, "--db", db, "--jobs", "2"});
    EXPECT_EQ(r.status, 0) << r.err;
    return result_rows(db);
  }
  TempDir dir_;
};

TEST_F(MpiCampaign, ThreeRanksStoreTheRowsOfTheLocalRunner) {
  const std::string plan = (dir_ / "part.toml").string();
  std::ofstream(plan) << demo_part("demo-part");
  const std::vector<std::string> reference = local_rows(plan);
  ASSERT_EQ(reference.size(), 12U);

  // two threads on each of the three ranks
  const std::string db = (dir_ / "mpi.db").string();
  const ProcessResult r = run_process(mpirun(3, {plan, "--db", db, "--jobs", "2"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("all 12 trials done"), std::string::npos) << r.out;
  EXPECT_EQ(result_rows(db), reference);
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(runners_and_claims(db), std::make_pair(0LL, 0LL));
  // every rank ran some of them
  const std::vector<int> per_rank = trials_per_rank(r.err);
  ASSERT_EQ(per_rank.size(), 3U) << r.err;
  int sum = 0;
  for (int n : per_rank) {
    EXPECT_GT(n, 0) << r.err;
    sum += n;
  }
  EXPECT_EQ(sum, 12);
}

TEST_F(MpiCampaign, AKilledRankLosesNothingAndTheNextRunResumes) {
  // a controller override, so that the trials' parameters must reach the worker ranks too
  const std::string plan = (dir_ / "soft.toml").string();
  std::ofstream(plan) << demo_part("demo-soft", "\n[controller]\ngrasp_stiffness = 110.0\n");
  const std::vector<std::string> reference = local_rows(plan);
  ASSERT_EQ(reference.size(), 12U);

  const std::string db = (dir_ / "killed.db").string();
  std::vector<std::string> before;
  {
    Job job(mpirun(3, {plan, "--db", db, "--jobs", "1"}), dir_.path());
    // half way: a third of the trials stored (the others run or wait), then rank 1 dies
    std::optional<long> worker;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(90);
    while (std::chrono::steady_clock::now() < until) {
      if (!worker) worker = rank_pid(job.err(), 1);
      if (worker && std::filesystem::exists(db) && stored_times(db).size() >= 4) break;
      ASSERT_FALSE(job.wait(0.05)) << "ended before the kill: " << job.err();
    }
    ASSERT_TRUE(worker) << job.err();
    before = stored_times(db);
    ASSERT_GE(before.size(), 4U);
    ASSERT_LT(before.size(), 12U) << "the campaign ended before the kill";
    ASSERT_EQ(::kill(static_cast<pid_t>(*worker), SIGKILL), 0);
    const std::optional<int> status = job.wait(60.0);
    ASSERT_TRUE(status) << "mpirun did not end the job after a rank died: " << job.err();
    EXPECT_NE(*status, 0) << job.err();
  }
  // nothing stored is lost or duplicated, and every stored row is the local runner's
  EXPECT_EQ(integrity(db), "ok");
  const std::vector<std::string> after_kill = stored_times(db);
  EXPECT_TRUE(std::includes(after_kill.begin(), after_kill.end(), before.begin(), before.end()));
  const std::vector<std::string> rows = result_rows(db);
  ASSERT_EQ(rows.size(), 12U);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const char count = rows[i].back();
    ASSERT_TRUE(count == '0' || count == '1') << rows[i];
    if (count == '1') {
      EXPECT_EQ(rows[i], reference[i]) << "position " << i;
    }
  }

  // the next run takes over what the dead job held and runs only the rest
  const ProcessResult resumed = run_process(mpirun(3, {plan, "--db", db, "--jobs", "1"}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("taking over from"), std::string::npos) << resumed.err;
  EXPECT_EQ(result_rows(db), reference);
  const std::vector<std::string> done = stored_times(db);
  EXPECT_EQ(done.size(), 12U);
  EXPECT_TRUE(std::includes(done.begin(), done.end(), after_kill.begin(), after_kill.end()))
      << "a result stored before the kill was stored again";
  EXPECT_EQ(integrity(db), "ok");
  EXPECT_EQ(runners_and_claims(db), std::make_pair(0LL, 0LL));
}

TEST_F(MpiCampaign, ARealHandCampaignIsRefusedAndNothingIsStored) {
  const std::string plan = (dir_ / "hand.toml").string();
  std::ofstream(plan) << rehearsal_campaign();
  const std::string db = (dir_ / "hand.db").string();
  const ProcessResult r = run_process(mpirun(2, {plan, "--db", db}));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("backend 'emulator' is one hand"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(db));
}

// rank 1 reads a changed object catalogue: its trials would differ from rank 0's plan
TEST_F(MpiCampaign, ARankWithOtherDataFilesIsRefusedAndNothingIsStored) {
  const std::filesystem::path data = dir_ / "data";
  std::filesystem::create_directories(data / "hands");
  const std::filesystem::path shipped = GRASPCTL_SOURCE_DIR "/data";
  std::filesystem::copy_file(shipped / "hands" / "dlr_hit2.toml", data / "hands" / "dlr_hit2.toml");
  std::ofstream(data / "objects.toml") << read_file(shipped / "objects.toml") << "# changed\n";
  const std::string plan = (dir_ / "part.toml").string();
  std::ofstream(plan) << demo_part("demo-part");
  const std::string db = (dir_ / "data.db").string();
  std::vector<std::string> argv = mpirun_with_options();
  argv.insert(argv.end(),
              {"-n", "1", GRASPCTL_MPI_BINARY, plan, "--db", db, ":", "-n", "1", "-x",
               "GRASPCTL_DATA_DIR=" + data.string(), GRASPCTL_MPI_BINARY, plan, "--db", db});
  const ProcessResult r = run_process(argv);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("rank 1 on"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("another hand model or object catalogue"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(db));
}

#if !GRASPCTL_HAVE_MPI
// a build without MPI: the same command line, and a clear refusal to run
TEST(GraspctlMpi, ABuildWithoutMpiRefusesToRun) {
  const ProcessResult r = run_process({GRASPCTL_MPI_BINARY, "--preset", "demo"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("built without MPI"), std::string::npos) << r.err;
  EXPECT_EQ(run_process({GRASPCTL_MPI_BINARY, "--help"}).status, 0);
}
#endif

}  // namespace
}  // namespace graspctl::test
