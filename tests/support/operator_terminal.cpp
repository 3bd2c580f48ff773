#include "tests/support/operator_terminal.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <stdexcept>

namespace graspctl::test {

ProcessResult run_graspctl_with_operator(const std::vector<std::string>& args,
                                         const std::vector<TerminalStep>& steps) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0)
    throw std::runtime_error("no pseudo-terminal");
  const std::string slave_name = ptsname(master);
  // the test holds the terminal's other end open too, so that it stays up whatever the child does
  const int slave = open(slave_name.c_str(), O_RDWR | O_NOCTTY);
  if (slave < 0) throw std::runtime_error("cannot open " + slave_name);
  int out_pipe[2];
  int err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> argv{GRASPCTL_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    dup2(slave, STDIN_FILENO);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(slave);
    close(master);
    close(out_pipe[0]);
    close(err_pipe[0]);
    close(out_pipe[1]);
    close(err_pipe[1]);
    std::vector<char*> c_args;
    for (const std::string& a : argv)
      c_args.push_back(const_cast<char*>(a.c_str()));
    c_args.push_back(nullptr);
    execvp(c_args[0], c_args.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);

  ProcessResult result;
  std::size_t step = 0;
  std::size_t seen = 0;  // stderr before this has answered earlier steps
  const auto type_due = [&] {
    while (step < steps.size()) {
      const std::string& prompt = steps[step].wait_for;
      const std::size_t at = prompt.empty() ? seen : result.err.find(prompt, seen);
      if (at == std::string::npos) return;
      seen = at + prompt.size();
      const std::string& text = steps[step].text;
      for (std::size_t done = 0; done < text.size();) {
        const ssize_t n = write(master, text.data() + done, text.size() - done);
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
      }
      ++step;
    }
  };
  type_due();
  std::array<pollfd, 3> fds{
      {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}, {master, POLLIN, 0}}};
  int open_pipes = 2;
  std::array<char, 4096> buf{};
  while (open_pipes > 0) {
    if (poll(fds.data(), fds.size(), -1) < 0) break;
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = read(fds[i].fd, buf.data(), buf.size());
      if (i == 2) {
        if (n <= 0) fds[i].fd = -1;  // the terminal's echo is not kept
        continue;
      }
      if (n <= 0) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_pipes;
        continue;
      }
      (i == 0 ? result.out : result.err).append(buf.data(), static_cast<std::size_t>(n));
      if (i == 1) type_due();
    }
  }
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  close(slave);
  close(master);
  result.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
  return result;
}

}  // namespace graspctl::test
