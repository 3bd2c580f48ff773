#pragma once
// Runs a program the way a user does, for integration tests: real binary, real exit status,
// stdout and stderr kept apart.

#include <filesystem>
#include <string>
#include <vector>

namespace graspctl::test {

struct ProcessResult {
  int status = -1;  // exit status, or 128 + signal number when killed by a signal
  std::string out;  // everything written to stdout
  std::string err;  // everything written to stderr
};

// Runs argv[0] with the arguments, in the working directory cwd (empty: the current one), with
// extra environment entries ("NAME=value") added.
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::filesystem::path& cwd = {},
                          const std::vector<std::string>& env = {});

// Runs argv[0] with stdin, stdout and stderr on /dev/null and no other descriptor of this process,
// and waits for it; returns its exit status (128 + signal number when killed by a signal). For a
// program that leaves a server behind (tmux new-session): the server keeps every descriptor it
// inherits, so a pipe it held would never close.
int run_process_quietly(const std::vector<std::string>& argv);

// Runs the graspctl binary under test with the arguments.
ProcessResult run_graspctl(const std::vector<std::string>& args,
                           const std::filesystem::path& cwd = {},
                           const std::vector<std::string>& env = {});

// One thing done at a terminal: once the program's stderr shows wait_for (searched after where
// the previous step's prompt was found; empty: at once), text is typed, then signal (0: none) is
// sent to the program, as Ctrl-C at the operator's terminal sends SIGINT.
struct TerminalStep {
  std::string wait_for;
  std::string text;
  int signal = 0;
};

// Runs argv[0] like run_process, but with a terminal on its stdin: a pseudo-terminal whose other
// end the test holds and types into by steps, each once its prompt shows (steps whose prompt never
// comes are not typed); stdout and stderr stay pipes.
ProcessResult run_process_with_operator(const std::vector<std::string>& argv,
                                        const std::vector<TerminalStep>& steps,
                                        const std::filesystem::path& cwd = {},
                                        const std::vector<std::string>& env = {});

// Runs argv[0] with a terminal on its stdin like run_process_with_operator, input typed at once
// (lines typed ahead, as a quick operator does).
ProcessResult run_process_on_terminal(const std::vector<std::string>& argv,
                                      const std::string& input,
                                      const std::filesystem::path& cwd = {},
                                      const std::vector<std::string>& env = {});

// Runs the graspctl binary under test with the arguments and a terminal on its stdin.
ProcessResult run_graspctl_on_terminal(const std::vector<std::string>& args,
                                       const std::string& input,
                                       const std::filesystem::path& cwd = {},
                                       const std::vector<std::string>& env = {});

// A fresh temporary directory, removed with everything in it when the object goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Reads a whole file ("" when it does not exist).
std::string read_file(const std::filesystem::path& path);

}  // namespace graspctl::test
