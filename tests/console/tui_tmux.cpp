#include "tests/console/tui_tmux.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "tests/support/process.hpp"

namespace graspctl::test {
namespace {

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

std::string graspctl_command(const std::vector<std::string>& args) {
  std::string cmd = quote(GRASPCTL_BINARY);
  for (const std::string& a : args)
    cmd += " " + quote(a);
  return cmd;
}

TmuxConsole::TmuxConsole(const std::filesystem::path& dir, int cols, int rows,
                         const std::string& command)
    : socket_(dir / "tmux.sock") {
  // -f /dev/null: no user configuration
  const int status = run_process_quietly({"tmux",
                                          "-f",
                                          "/dev/null",
                                          "-S",
                                          socket_.string(),
                                          "new-session",
                                          "-d",
                                          "-s",
                                          "console",
                                          "-x",
                                          std::to_string(cols),
                                          "-y",
                                          std::to_string(rows),
                                          "-e",
                                          "LANG=C.UTF-8",
                                          "-e",
                                          "LC_ALL=C.UTF-8",
                                          "sh",
                                          "-c",
                                          command});
  if (status != 0) throw std::runtime_error("tmux new-session failed");
  // remain-on-exit keeps the last screen readable after the command ends
  run({"set-option", "-t", "console", "remain-on-exit", "on"});
}

TmuxConsole::~TmuxConsole() {
  run_process_quietly({"tmux", "-S", socket_.string(), "kill-server"});
}

std::string TmuxConsole::run(const std::vector<std::string>& args) const {
  std::vector<std::string> argv{"tmux", "-S", socket_.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult r = run_process(argv);
  return r.out;
}

void TmuxConsole::keys(const std::vector<std::string>& names) {
  std::vector<std::string> args{"send-keys", "-t", "console"};
  args.insert(args.end(), names.begin(), names.end());
  run(args);
}

void TmuxConsole::type(const std::string& text) {
  run({"send-keys", "-t", "console", "-l", text});
}

std::string TmuxConsole::screen(bool escapes) {
  if (escapes) return run({"capture-pane", "-p", "-e", "-t", "console"});
  return run({"capture-pane", "-p", "-t", "console"});
}

bool TmuxConsole::wait_for(const std::function<bool(const std::string&)>& pred,
                           std::chrono::milliseconds deadline, bool escapes) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  // most screens come within a redraw or two: read again soon at first, then every 40 ms
  std::chrono::milliseconds pause(10);
  for (;;) {
    last_ = screen(escapes);
    if (pred(last_)) return true;
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(pause);
    pause = std::min(2 * pause, std::chrono::milliseconds(40));
  }
}

bool TmuxConsole::wait_for_text(const std::string& text, std::chrono::milliseconds deadline) {
  return wait_for([&](const std::string& s) { return s.find(text) != std::string::npos; },
                  deadline);
}

bool TmuxConsole::wait_for_all(const std::vector<std::string>& present,
                               const std::vector<std::string>& absent,
                               std::chrono::milliseconds deadline) {
  return wait_for(
      [&](const std::string& s) {
        return std::all_of(present.begin(), present.end(),
                           [&](const std::string& p) { return s.find(p) != std::string::npos; }) &&
               std::none_of(absent.begin(), absent.end(),
                            [&](const std::string& a) { return s.find(a) != std::string::npos; });
      },
      deadline);
}

bool TmuxConsole::wait_for_end(std::chrono::milliseconds deadline) {
  return wait_for([&](const std::string&) { return pane_format("pane_dead") == "1"; }, deadline);
}

void TmuxConsole::resize(int cols, int rows) {
  run({"resize-window", "-t", "console", "-x", std::to_string(cols), "-y", std::to_string(rows)});
}

std::string TmuxConsole::pane_format(const std::string& name) {
  std::string out = run({"display-message", "-p", "-t", "console", "#{" + name + "}"});
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r'))
    out.pop_back();
  return out;
}

}  // namespace graspctl::test
