#pragma once
//! The operator console: four panes (campaigns, live, map, query) under a title bar with the pane
//! tabs, a status line and an htop-style key bar. The screen is drawn from what the workers publish
//! and the console's own state only, so a resize or any redraw shows the same thing. App is
//! separate from Terminal so that its drawing and key handling can be tested on a TextCanvas.

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "console/tui/canvas.hpp"
#include "console/tui/data.hpp"
#include "console/tui/guide.hpp"
#include "console/tui/line_editor.hpp"
#include "console/tui/log.hpp"
#include "console/tui/terminal.hpp"
#include "console/tui/verdict_form.hpp"
#include "console/tui/workers.hpp"

namespace graspctl::tui {

//! A key and what it does, for the key bar and the help screen.
struct KeyHint {
  std::string key;
  std::string label;
  bool disabled = false;  //!< shown dimmed: the key says why it does nothing now
};

class App;

//! What a prompt offers besides its text.
struct PromptOptions {
  std::string history;                  //!< the name its entries are kept under ("": none kept)
  std::vector<std::string> candidates;  //!< what Tab completes, listed above the prompt
  //! the typed text's problem, shown as it is typed ("" when there is none)
  std::function<std::string(const std::string&)> check;
};

//! One answer of a choice dialog: its key, what it says, what it does.
struct Choice {
  char32_t key;
  std::string label;
  std::function<void()> action;
};

//! One pane of the console.
class Pane {
 public:
  explicit Pane(App& app) : app_(app) {}
  virtual ~Pane() = default;
  Pane(const Pane&) = delete;
  Pane& operator=(const Pane&) = delete;

  virtual std::string title() const = 0;
  //! Draws the pane into rows [top, top + height) of the canvas.
  virtual void draw(Canvas& canvas, int top, int height) = 0;
  //! Handles a key the console did not take; false if the pane has no use for it.
  virtual bool handle(const Key& key) = 0;
  //! The pane's keys for the key bar.
  virtual std::vector<KeyHint> hints() const = 0;
  //! The pane's keys for the help screen (by default those of the key bar).
  virtual std::vector<KeyHint> help() const { return hints(); }
  //! Whether '/' filters this pane.
  virtual bool filterable() const { return false; }
  virtual std::string filter() const { return {}; }
  //! Applies a filter; throws ConfigError when it is malformed (the old one stays).
  virtual void set_filter(const std::string& /*text*/) {}

 protected:
  App& app_;
};

//! Everything the console is built from.
struct AppConfig {
  std::string db_label;                    //!< the database as the title bar names it
  std::filesystem::path db_path;           //!< its file, which no export may replace
  DataSourceFactory data;                  //!< opens the database (in the database worker)
  CampaignRunFn run;                       //!< runs a campaign (in the run worker)
  std::chrono::milliseconds poll{500};     //!< how often the database is re-read
  std::filesystem::path export_dir = ".";  //!< where exports go unless a path is typed
  //! who judges real-hand trials; empty: asked (default $USER) when the first one needs it
  std::string operator_name;
  //! why the database cannot be written (empty: it can): the keys that write are disabled
  std::string read_only;
  //! where the log went when it could not go beside the database (empty: beside it), said at
  //! start-up
  std::string log_elsewhere;
  //! how long a message that is not an error stays on the status line (errors stay until they
  //! are replaced or Esc clears them)
  std::chrono::milliseconds message_life{8000};
};

class App {
 public:
  enum PaneId : int { kCampaigns = 0, kLive = 1, kMap = 2, kQuery = 3, kPaneCount = 4 };

  App(AppConfig config, Log& log);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  //! Draws the whole screen from the current state and what the workers publish.
  void draw(Canvas& canvas);
  //! Handles one key.
  void handle(const Key& key);
  //! A termination signal arrived: stop the work after the trials in progress, then end.
  void on_signal(int sig);
  //! The signal that ended the console (0: it was quit), once run() has returned.
  int ended_by_signal() const noexcept { return ended_by_signal_; }
  //! What to print when a signal ended it: the signal and what became of the work that ran.
  std::string signal_report() const;
  //! The emergency stop (F12, in every mode): the running real-hand trial stops the hand in its
  //! next control cycle and ends as an error "emergency_stop", other work stops as a stop would;
  //! a red banner stays until the operator acknowledges it (Enter).
  void emergency_stop();
  //! True while the emergency-stop banner waits for its acknowledgement.
  bool emergency_banner() const noexcept { return estop_banner_; }
  //! True once the console should end (quit confirmed and no work left running).
  bool done() const;
  //! The main loop on a terminal; returns when done().
  void run(Terminal& terminal);

  // for the panes
  DbWorker& db() { return *db_; }
  RunWorker& runner() { return *runner_; }
  Log& log() { return log_; }
  const AppConfig& config() const { return config_; }
  void message(std::string text, bool error = false);
  void show(PaneId pane);
  PaneId current() const { return current_; }
  //! The campaign the map and query panes show.
  const std::string& campaign() const { return campaign_; }
  void select_campaign(const std::string& name);
  //! Asks for one line of text on the status line; on Enter, done is called with it (a
  //! ConfigError it throws is shown and the prompt stays).
  void prompt(std::string question, std::string initial,
              std::function<void(const std::string&)> done, PromptOptions options = {});
  //! The last entry given at the prompts of that history name ("" when none).
  std::string last_entry(const std::string& history) const;
  //! Calls write, at once if nothing is at path, else once the operator agrees to replace it.
  void write_or_ask(const std::string& path, std::function<void()> write);
  //! A dialog of lines with one key per answer; Esc cancels.
  void choose(std::vector<std::string> lines, std::vector<Choice> choices);
  Pane& pane(PaneId id) { return *panes_[static_cast<std::size_t>(id)]; }
  //! The operator of this session (empty until given).
  const std::string& operator_name() const noexcept { return operator_; }
  //! Asks for the operator's name (default $USER) on the status line.
  void ask_operator();
  //! The guide's latest request, as the screen last copied it.
  const GuideRequest& guide_request() const noexcept { return guide_; }
  //! Opens the verdict form again after Esc hid it; false when no verdict is awaited.
  bool open_form();
  //! Why the last run of the campaign failed (empty when it did not).
  std::string run_failure(const std::string& campaign) const;
  //! Refuses, with the reason on the status line, an action that writes to a read-only
  //! database; true when it did.
  bool refuse_write(const std::string& action);

 private:
  enum class Mode { kNormal, kHelp, kConfirmQuit, kInput, kChoice, kForm, kQuitting };

  void draw_title(Canvas& c);
  void draw_status(Canvas& c);
  void draw_keys(Canvas& c);
  void draw_help(Canvas& c);
  std::vector<std::string> help_lines() const;
  void draw_dialog(Canvas& c, const std::vector<std::string>& text);
  void handle_input(const Key& key);
  void handle_choice(const Key& key);
  void draw_input(Canvas& c);
  void handle_form(const Key& key);
  void ask_quit();
  //! Follows the guide of a real-hand run: shows the placement, opens the verdict form, closes a
  //! form nobody waits for any more.
  void sync_guide();
  //! The banner in rows [top, top + height): what was stopped, as it is now.
  void draw_banner(Canvas& c, int top, int height);
  std::vector<std::string> banner_lines(int width) const;
  //! Follows the run worker: says on the status line when the trials begin and how the run
  //! ended (its error in red, the campaign's row marked).
  void sync_run();

  AppConfig config_;
  Log& log_;
  std::unique_ptr<DbWorker> db_;
  std::unique_ptr<RunWorker> runner_;
  std::vector<std::unique_ptr<Pane>> panes_;
  PaneId current_ = kCampaigns;
  Mode mode_ = Mode::kNormal;
  int ended_by_signal_ = 0;
  std::string campaign_;
  std::string message_;
  bool message_error_ = false;
  std::chrono::steady_clock::time_point message_until_{};  // when a message that is no error goes
  std::uint64_t message_count_ = 0;                        // messages given so far
  std::uint64_t jobs_seen_ = 0;  // the database worker's last job already shown
  int help_top_ = 0;             // the help's first line shown
  bool too_small_ = false;       // the last screen drawn was too small to show anything
  std::uint64_t run_seen_ = 0;   // the run worker's last progress already followed
  bool start_shown_ = false;     // the running work's start was said
  std::map<std::string, std::string> failures_;  // campaign: why its last run failed
  // real-hand mode
  std::string operator_;
  GuideRequest guide_;            // the latest request copied from the guide
  std::uint64_t guide_seen_ = 0;  // its number
  VerdictForm form_;              // the verdict form of the latest judge request
  bool form_pending_ = false;     // to open once the mode is normal again
  bool estop_banner_ = false;     // the emergency stop was pressed, not yet acknowledged
  std::string estop_what_;        // what it stopped
  bool estop_running_ = false;    // work was running when it was pressed
  // the input line (filter or prompt)
  std::string input_question_;
  LineEditor input_;
  PromptOptions input_options_;
  PromptHistory history_;
  std::function<void(const std::string&)> input_done_;
  std::uint64_t input_messages_ = 0;  // messages given before the prompt opened
  // the choice dialog
  std::vector<std::string> choice_lines_;
  std::vector<Choice> choices_;
};

//! The smallest screen the console draws on; below it, it asks for a larger terminal.
inline constexpr int kMinRows = 12;
inline constexpr int kMinCols = 60;

}  // namespace graspctl::tui
