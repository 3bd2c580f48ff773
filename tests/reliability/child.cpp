#include "tests/reliability/child.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "tests/support/fixtures.hpp"
#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

std::filesystem::path fresh_folder() {
  std::string pattern = (std::filesystem::temp_directory_path() / "graspctl-child-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

std::vector<std::string> environment_with(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e)
    env.emplace_back(*e);
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

// SQLite's own reading of a file, outside graspctl (no checks, no migration)
struct RawDb {
  explicit RawDb(const std::filesystem::path& path) {
    if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK)
      throw std::runtime_error("cannot open " + path.string());
    sqlite3_busy_timeout(db, 10000);
  }
  ~RawDb() { sqlite3_close(db); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;
  // every row of a query, its columns joined with '|'
  std::vector<std::string> rows(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("cannot prepare: ") + sqlite3_errmsg(db));
    std::vector<std::string> out;
    int rc = 0;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      std::string line;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        const auto* text = sqlite3_column_text(s, i);
        if (i > 0) line.push_back('|');
        line.append(text != nullptr ? reinterpret_cast<const char*>(text) : "NULL");
      }
      out.push_back(line);
    }
    const std::string error = sqlite3_errmsg(db);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw std::runtime_error("cannot read: " + error);
    return out;
  }
  sqlite3* db = nullptr;
};

}  // namespace

Child::Child(const std::vector<std::string>& args, const std::vector<std::string>& prefix,
             const std::vector<std::string>& env)
    : dir_(fresh_folder()) {
  std::vector<std::string> argv = prefix;
  // another build may be put to the same tests (an older release, to compare)
  const char* binary = std::getenv("GRASPCTL_TEST_BINARY");
  argv.emplace_back(binary != nullptr && *binary != '\0' ? binary : GRASPCTL_BINARY);
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (std::string& a : argv)
    cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::vector<std::string> environment = environment_with(env);
  std::vector<char*> cenv;
  for (std::string& e : environment)
    cenv.push_back(e.data());
  cenv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  const std::string out = (dir_ / "out").string();
  const std::string err = (dir_ / "err").string();
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawnp(&pid_, cargv[0], &actions, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv.front());
}

Child::~Child() {
  if (!status_) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::seconds(10));
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void Child::signal(int sig) const {
  if (!status_) ::kill(pid_, sig);
}

std::optional<int> Child::wait(std::chrono::duration<double> timeout) {
  if (status_) return status_;
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return status_;
    }
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string Child::out() const {
  return read_file(dir_ / "out");
}

std::string Child::err() const {
  return read_file(dir_ / "err");
}

Timed run_with_deadline(const std::vector<std::string>& args, double deadline_s,
                        const std::vector<std::string>& prefix,
                        const std::vector<std::string>& env) {
  const auto t0 = std::chrono::steady_clock::now();
  Child child(args, prefix, env);
  Timed t;
  const std::optional<int> status = child.wait(std::chrono::duration<double>(deadline_s));
  if (!status) {
    child.signal(SIGKILL);
    child.wait(std::chrono::seconds(10));
  }
  t.status = status.value_or(-1);
  t.out = child.out();
  t.err = child.err();
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

std::map<std::string, std::string> folder_files(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file()) files[entry.path().filename().string()] = read_file(entry.path());
  return files;
}

std::vector<std::string> result_rows(const std::filesystem::path& db) {
  RawDb raw(db);
  return raw.rows(
      "SELECT t.position, t.object, t.form, t.approach, t.strategy, t.offset_x_mm, "
      "t.offset_y_mm, t.repetition, t.seed, t.params, v.outcome, v.failure_reason, "
      "v.approach_displacement_mm, v.approach_tilt_deg, v.first_contact_finger, "
      "v.first_contact_time_s, v.contact_times_s, v.grasp_forces_n, v.lift_height_mm, "
      "v.hold_slip_mm, v.grasp_tilt_deg, v.final_tilt_deg, v.simulated_time_s, "
      "v.solver_messages, v.note, v.judged_by, (SELECT count(*) FROM results r WHERE r.trial_id "
      "= t.id) FROM trials t LEFT JOIN trial_results v ON v.trial_id = t.id ORDER BY "
      "t.campaign_id, "
      "t.position");
}

std::string integrity(const std::filesystem::path& db) {
  RawDb raw(db);
  std::string out;
  for (const std::string& line : raw.rows("PRAGMA integrity_check"))
    out += (out.empty() ? "" : "; ") + line;
  return out;
}

void sql_exec(const std::filesystem::path& db, const std::string& sql) {
  RawDb raw(db);
  char* message = nullptr;
  if (sqlite3_exec(raw.db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string what = message != nullptr ? message : "?";
    sqlite3_free(message);
    throw std::runtime_error(fmt::format("{}: {}", db.string(), what));
  }
}

long long count_of(const std::filesystem::path& db, const std::string& sql) {
  RawDb raw(db);
  return std::stoll(raw.rows(sql).at(0));
}

std::pair<long long, long long> runners_and_claims(const std::filesystem::path& db) {
  return {count_of(db, "SELECT count(*) FROM runners"),
          count_of(db, "SELECT count(*) FROM claims")};
}

bool wait_for_two_in_progress(const std::filesystem::path& db, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    try {
      if (std::filesystem::exists(db) && count_of(db, "SELECT count(*) FROM results") > 0 &&
          count_of(db, "SELECT count(*) FROM claims") == 2)
        return true;
    } catch (const std::runtime_error&) {
      // the file is there, its schema not yet
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::string short_campaign(const std::string& name, int cells, int reps, int seed) {
  CampaignFile file;
  file.name = name;
  file.repetitions = reps;
  file.seed = seed;
  file.x_mm = {0.0, 10.0 * (cells - 1)};
  file.tables =
      "[sweep]\ntrial.squeeze_wait = [0]\ntrial.lift_time = [0.25]\ntrial.hold_time = [0.2]\n";
  return file.toml();
}

std::vector<std::string> as_unprivileged() {
  if (geteuid() != 0) return {};
  return {"setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "--"};
}

}  // namespace graspctl::test
