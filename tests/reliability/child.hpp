#pragma once
// The graspctl binary run in the background for the crash and fault suite: its output into
// files, signalled at a chosen moment, waited for with a deadline; and what the suite compares:
// a folder's files byte for byte, a database's results without their times, its integrity.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace graspctl::test {

// One graspctl process started in the background (stdin /dev/null, stdout and stderr into
// files beside each other in a folder of its own). Killed and collected when it goes.
class Child {
 public:
  // runs prefix... GRASPCTL_BINARY args... (a prefix such as "setpriv ... --" runs it as
  // another user), with extra environment entries
  explicit Child(const std::vector<std::string>& args, const std::vector<std::string>& prefix = {},
                 const std::vector<std::string>& env = {});
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();

  pid_t pid() const { return pid_; }
  void signal(int sig) const;
  // the exit status (128 + signal number when a signal ended it), or nullopt after the timeout
  std::optional<int> wait(std::chrono::duration<double> timeout);
  // what it has written so far
  std::string out() const;
  std::string err() const;

 private:
  std::filesystem::path dir_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// A foreground run of graspctl with a deadline: status (or -1 when it hung and was killed),
// stdout, stderr, and how long it took.
struct Timed {
  int status = -1;
  std::string out, err;
  double seconds = 0.0;
};
Timed run_with_deadline(const std::vector<std::string>& args, double deadline_s = 60.0,
                        const std::vector<std::string>& prefix = {},
                        const std::vector<std::string>& env = {});

// Every file in a folder (not its subfolders) by name, with its bytes.
std::map<std::string, std::string> folder_files(const std::filesystem::path& dir);

// The results of a database, one line per planned trial in plan order, every column of
// trial_results but finished_at and wall_time_s (and trial_id), "-" for a trial without one.
std::vector<std::string> result_rows(const std::filesystem::path& db);

// PRAGMA integrity_check of a database file, "ok" when sound.
std::string integrity(const std::filesystem::path& db);

// Runs SQL on a database file through plain SQLite; throws std::runtime_error when it fails.
void sql_exec(const std::filesystem::path& db, const std::string& sql);

// count(*) of a query on a database file, through plain SQLite.
long long count_of(const std::filesystem::path& db, const std::string& sql);

// The runner and claim rows a database holds: {0, 0} once every run of it has ended.
std::pair<long long, long long> runners_and_claims(const std::filesystem::path& db);

// Waits until a run on db has stored a trial and runs two (two claims), at most timeout_s;
// false when it never came to that.
bool wait_for_two_in_progress(const std::filesystem::path& db, double timeout_s = 60.0);

// A campaign of short simulated trials (the script cut to its shortest: no squeeze wait, a
// 0.25 s lift, a 0.2 s hold): the glue stick, 2 fingers, top, offsets x from 0 to 10 * (cells
// - 1) mm, reps repetitions, both strategies: 2 * cells * reps trials.
std::string short_campaign(const std::string& name, int cells, int reps, int seed = 11);

// The prefix that runs a command as the unprivileged user nobody when this process is root (so
// that file permissions hold), empty otherwise.
std::vector<std::string> as_unprivileged();

}  // namespace graspctl::test
