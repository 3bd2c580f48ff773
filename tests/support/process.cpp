#include "tests/support/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace graspctl::test {
namespace {

// What the child runs, made before the fork: after it, in a process with threads, only
// async-signal-safe calls are safe, so the child neither allocates nor changes its environment.
struct ChildCommand {
  std::vector<std::string> env;  // this process's environment with the extra entries
  std::vector<char*> argv;       // null-terminated, into the caller's strings
  std::vector<char*> envp;       // null-terminated, into env
  std::string cwd;               // empty: stay where the parent is
};

// The command for argv in cwd, its environment this process's with each extra "NAME=value"
// entry put in place of NAME's, or added.
ChildCommand child_command(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                           const std::vector<std::string>& extra_env) {
  ChildCommand c;
  for (char** e = environ; *e != nullptr; ++e)
    c.env.emplace_back(*e);
  for (const std::string& entry : extra_env) {
    const std::string name = entry.substr(0, entry.find('=')) + "=";
    const auto same = std::find_if(c.env.begin(), c.env.end(),
                                   [&](const std::string& e) { return e.rfind(name, 0) == 0; });
    if (same != c.env.end()) {
      *same = entry;
    } else {
      c.env.push_back(entry);
    }
  }
  for (const std::string& a : argv)
    c.argv.push_back(const_cast<char*>(a.c_str()));
  c.argv.push_back(nullptr);
  for (std::string& e : c.env)
    c.envp.push_back(e.data());
  c.envp.push_back(nullptr);
  c.cwd = cwd.string();
  return c;
}

// In the child after fork: stdio[0], [1] and [2] on stdin, stdout and stderr, and every other
// descriptor closed, those this process made and those it inherited (a program that forks a
// server, as tmux does, would keep them open for the server's life); then into the command's
// directory and the command in place of this process (exit status 127 when it cannot start).
[[noreturn]] void exec_child(const ChildCommand& command, const std::array<int, 3>& stdio) {
  for (int i = 0; i < 3; ++i) {
    const int fd = stdio[static_cast<std::size_t>(i)];
    // a duplicate is open across exec; a descriptor already in place has its close-on-exec off
    if (fd != i) {
      dup2(fd, i);
    } else {
      fcntl(i, F_SETFD, 0);
    }
  }
  close_range(3, ~0U, 0);
  if (!command.cwd.empty() && chdir(command.cwd.c_str()) != 0) _exit(127);
  execvpe(command.argv[0], command.argv.data(), command.envp.data());
  _exit(127);
}

// Forks and runs argv[0] through exec_child, stdin from stdin_fd (-1: /dev/null), stdout and
// stderr into pipes whose read ends the parent keeps.
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
            const std::vector<std::string>& env, int stdin_fd, int& out_fd, int& err_fd) {
  const ChildCommand command = child_command(argv, cwd, env);
  const int null = stdin_fd >= 0 ? -1 : open("/dev/null", O_RDONLY | O_CLOEXEC);
  int out_pipe[2];
  int err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) exec_child(command, {stdin_fd >= 0 ? stdin_fd : null, out_pipe[1], err_pipe[1]});
  if (null >= 0) close(null);
  close(out_pipe[1]);
  close(err_pipe[1]);
  out_fd = out_pipe[0];
  err_fd = err_pipe[0];
  return pid;
}

// Reads the child's stdout and stderr until both pipes close (and closes them), calling on_err
// (if set) after each piece of stderr; what comes from drained_fd (-1: none) is read too, so that
// its writer never blocks, and dropped.
void collect_output(int out_fd, int err_fd, int drained_fd, ProcessResult& result,
                    const std::function<void()>& on_err = {}) {
  std::array<pollfd, 3> fds{{{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}, {drained_fd, POLLIN, 0}}};
  int open_pipes = 2;
  std::array<char, 4096> buf{};
  while (open_pipes > 0) {
    if (poll(fds.data(), fds.size(), -1) < 0) break;
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = read(fds[i].fd, buf.data(), buf.size());
      if (i == 2) {
        if (n <= 0) fds[i].fd = -1;  // its owner closes it
        continue;
      }
      if (n <= 0) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_pipes;
        continue;
      }
      (i == 0 ? result.out : result.err).append(buf.data(), static_cast<std::size_t>(n));
      if (i == 1 && on_err) on_err();
    }
  }
}

// Writes all of text to fd (stops early if the other end is gone).
void write_all(int fd, const std::string& text) {
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
}

// The exit status of the child, or 128 + the signal that killed it.
int wait_for_exit(pid_t pid) {
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  return WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
}

// The graspctl binary under test with the arguments.
std::vector<std::string> graspctl_argv(const std::vector<std::string>& args) {
  std::vector<std::string> argv{GRASPCTL_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                          const std::vector<std::string>& env) {
  int out_fd = -1;
  int err_fd = -1;
  const pid_t pid = spawn(argv, cwd, env, -1, out_fd, err_fd);
  ProcessResult result;
  collect_output(out_fd, err_fd, -1, result);
  result.status = wait_for_exit(pid);
  return result;
}

int run_process_quietly(const std::vector<std::string>& argv) {
  const ChildCommand command = child_command(argv, {}, {});
  const int null = open("/dev/null", O_RDWR | O_CLOEXEC);
  if (null < 0) throw std::runtime_error("cannot open /dev/null");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) exec_child(command, {null, null, null});
  close(null);
  return wait_for_exit(pid);
}

ProcessResult run_graspctl(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                           const std::vector<std::string>& env) {
  return run_process(graspctl_argv(args), cwd, env);
}

ProcessResult run_process_with_operator(const std::vector<std::string>& argv,
                                        const std::vector<TerminalStep>& steps,
                                        const std::filesystem::path& cwd,
                                        const std::vector<std::string>& env) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0)
    throw std::runtime_error("no pseudo-terminal");
  const std::string slave_name = ptsname(master);
  // the test keeps the terminal's other end open too, so that it stays up whatever the child does
  const int slave = open(slave_name.c_str(), O_RDWR | O_NOCTTY);
  if (slave < 0) throw std::runtime_error("cannot open " + slave_name);
  int out_fd = -1;
  int err_fd = -1;
  const pid_t pid = spawn(argv, cwd, env, slave, out_fd, err_fd);
  ProcessResult result;
  std::size_t step = 0;
  std::size_t seen = 0;  // stderr before this has answered earlier steps
  const auto type_due = [&] {
    while (step < steps.size()) {
      const std::string& prompt = steps[step].wait_for;
      const std::size_t at = prompt.empty() ? seen : result.err.find(prompt, seen);
      if (at == std::string::npos) return;
      seen = at + prompt.size();
      write_all(master, steps[step].text);
      if (steps[step].signal != 0) kill(pid, steps[step].signal);
      ++step;
    }
  };
  type_due();
  collect_output(out_fd, err_fd, master, result, type_due);  // the terminal's echo is not kept
  result.status = wait_for_exit(pid);
  close(slave);
  close(master);
  return result;
}

ProcessResult run_process_on_terminal(const std::vector<std::string>& argv,
                                      const std::string& input, const std::filesystem::path& cwd,
                                      const std::vector<std::string>& env) {
  // typed at once: a terminal in canonical mode hands the program one line per read
  return run_process_with_operator(argv, {{"", input}}, cwd, env);
}

ProcessResult run_graspctl_on_terminal(const std::vector<std::string>& args,
                                       const std::string& input, const std::filesystem::path& cwd,
                                       const std::vector<std::string>& env) {
  return run_process_on_terminal(graspctl_argv(args), input, cwd, env);
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "graspctl-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace graspctl::test
