#include "tests/support/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace graspctl::test {
namespace {

// In the child after fork: stdin from stdin_fd (-1: /dev/null), stdout and stderr into the write
// ends of the pipes, every other descriptor the parent made closed; then into cwd, the extra
// environment entries added, and argv[0] in place of this process (exit status 127 when it
// cannot start).
[[noreturn]] void exec_child(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                             const std::vector<std::string>& env, int stdin_fd,
                             const int (&out_pipe)[2], const int (&err_pipe)[2], int parent_fd) {
  const int in = stdin_fd >= 0 ? stdin_fd : open("/dev/null", O_RDONLY);
  dup2(in, STDIN_FILENO);
  dup2(out_pipe[1], STDOUT_FILENO);
  dup2(err_pipe[1], STDERR_FILENO);
  // only the duplicates on stdin, stdout and stderr stay open in the child
  if (in != STDIN_FILENO) close(in);
  if (parent_fd >= 0) close(parent_fd);
  close(out_pipe[0]);
  close(err_pipe[0]);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
  for (const std::string& e : env)
    putenv(const_cast<char*>(e.c_str()));
  std::vector<char*> args;
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execvp(args[0], args.data());
  _exit(127);
}

// Forks and runs argv[0] through exec_child; the parent keeps the read ends of the pipes.
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
            const std::vector<std::string>& env, int stdin_fd, int parent_fd, int& out_fd,
            int& err_fd) {
  int out_pipe[2];
  int err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) exec_child(argv, cwd, env, stdin_fd, out_pipe, err_pipe, parent_fd);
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
  const pid_t pid = spawn(argv, cwd, env, -1, -1, out_fd, err_fd);
  ProcessResult result;
  collect_output(out_fd, err_fd, -1, result);
  result.status = wait_for_exit(pid);
  return result;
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
  const pid_t pid = spawn(argv, cwd, env, slave, master, out_fd, err_fd);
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
