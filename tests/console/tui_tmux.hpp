// Runs the console in a detached tmux session of a fixed size, the way an operator's terminal
// would: keys go in with send-keys, the screen comes back with capture-pane, and every wait polls
// the screen until a deadline instead of sleeping a fixed time.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace graspctl::test {

class TmuxConsole {
 public:
  //! Starts a private tmux server (its socket in dir) with one window of cols x rows running
  //! command through sh; the pane stays after the command ends so that its last screen can be read.
  TmuxConsole(const std::filesystem::path& dir, int cols, int rows, const std::string& command);
  ~TmuxConsole();
  TmuxConsole(const TmuxConsole&) = delete;
  TmuxConsole& operator=(const TmuxConsole&) = delete;

  //! Sends tmux key names ("Tab", "BTab", "F1", "Enter", "Down", "C-c", "q", ...).
  void keys(const std::vector<std::string>& names);
  //! Types text literally.
  void type(const std::string& text);
  //! The visible screen as text, one line per row; with escapes, colours and attributes as SGR
  //! escape sequences (capture-pane -e).
  std::string screen(bool escapes = false);
  //! Polls the screen until pred holds or the deadline passes; returns whether it held.
  bool wait_for(const std::function<bool(const std::string&)>& pred,
                std::chrono::milliseconds deadline = std::chrono::seconds(10),
                bool escapes = false);
  //! Polls until the screen contains text.
  bool wait_for_text(const std::string& text,
                     std::chrono::milliseconds deadline = std::chrono::seconds(10));
  //! Polls until one screen contains every one of present and none of absent: a frame that the
  //! terminal has only half drawn, or a state on its way, does not count.
  bool wait_for_all(const std::vector<std::string>& present,
                    const std::vector<std::string>& absent = {},
                    std::chrono::milliseconds deadline = std::chrono::seconds(10));
  //! Polls until the pane's command has ended (the pane is dead).
  bool wait_for_end(std::chrono::milliseconds deadline = std::chrono::seconds(10));
  //! The screen that the last wait read last (the one that satisfied it, if it held).
  const std::string& last_screen() const { return last_; }
  //! Resizes the window (and so the console's terminal).
  void resize(int cols, int rows);
  //! A format variable of the pane, e.g. "alternate_on", "cursor_flag", "pane_dead".
  std::string pane_format(const std::string& name);

 private:
  std::string run(const std::vector<std::string>& args) const;
  std::filesystem::path socket_;
  std::string last_;
};

//! The command line that starts the graspctl under test in a UTF-8 locale, quoted for sh.
std::string graspctl_command(const std::vector<std::string>& args);

}  // namespace graspctl::test
