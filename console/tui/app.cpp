#include "console/tui/app.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <csignal>
#include <cwchar>

#include <unistd.h>

#include "console/tui/panes.hpp"
#include "controller/errors.hpp"

namespace graspctl::tui {
namespace {

constexpr Style kTitleStyle{ColorPair::kHeader, true};
constexpr Style kTabStyle{ColorPair::kHeader};
constexpr Style kActiveTab{ColorPair::kDefault, true, true};
constexpr Style kKeyName{ColorPair::kDefault, true};
constexpr Style kKeyLabel{ColorPair::kKeyLabel};
constexpr Style kError{ColorPair::kBad, true};
constexpr Style kRunning{ColorPair::kWarn, true};
constexpr Style kDialog{ColorPair::kAlert, true};

}  // namespace

App::App(AppConfig config, Log& log) : config_(std::move(config)), log_(log) {
  db_ = std::make_unique<DbWorker>(config_.data, log_, config_.poll);
  runner_ = std::make_unique<RunWorker>(config_.run, log_);
  panes_.push_back(std::make_unique<CampaignsPane>(*this));
  panes_.push_back(std::make_unique<LivePane>(*this));
  panes_.push_back(std::make_unique<MapPane>(*this));
  panes_.push_back(std::make_unique<QueryPane>(*this));
}

// the run worker first: it may still be storing a trial when the console ends
App::~App() {
  runner_.reset();
  db_.reset();
}

void App::message(std::string text, bool error) {
  if (error) log_.write("error shown: " + text);
  message_ = std::move(text);
  message_error_ = error;
}

void App::show(PaneId pane) {
  current_ = pane;
}

void App::select_campaign(const std::string& name) {
  if (name == campaign_) return;
  campaign_ = name;
  db_->focus(name);
}

void App::prompt(std::string question, std::string initial,
                 std::function<void(const std::string&)> done) {
  input_question_ = std::move(question);
  input_ = widen(initial);
  input_done_ = std::move(done);
  mode_ = Mode::kInput;
}

bool App::done() const {
  return mode_ == Mode::kQuitting && !runner_->running();
}

void App::ask_quit() {
  if (runner_->running()) {
    mode_ = Mode::kConfirmQuit;
  } else {
    log_.write("quit");
    mode_ = Mode::kQuitting;
  }
}

void App::on_signal(int sig) {
  log_.write(
      fmt::format("signal {} received: stopping after the trials in progress and ending", sig));
  runner_->request_stop();
  mode_ = Mode::kQuitting;
}

void App::handle(const Key& key) {
  using K = Key::Kind;
  if (key.kind == K::kNone || key.kind == K::kResize) return;
  switch (mode_) {
    case Mode::kQuitting:
      return;
    case Mode::kHelp:
      mode_ = Mode::kNormal;
      return;
    case Mode::kConfirmQuit:
      if (key.is(U'y') || key.is(U'Y')) {
        log_.write("quit confirmed: stopping the campaign after the trials in progress");
        runner_->request_stop();
        mode_ = Mode::kQuitting;
      } else {
        mode_ = Mode::kNormal;
      }
      return;
    case Mode::kInput:
      handle_input(key);
      return;
    case Mode::kNormal:
      break;
  }
  if (key.kind == K::kF1 || key.is(U'?')) {
    mode_ = Mode::kHelp;
  } else if (key.kind == K::kTab) {
    current_ = static_cast<PaneId>((current_ + 1) % kPaneCount);
  } else if (key.kind == K::kBackTab) {
    current_ = static_cast<PaneId>((current_ + kPaneCount - 1) % kPaneCount);
  } else if (key.kind == K::kChar && key.ch >= U'1' && key.ch < U'1' + kPaneCount) {
    current_ = static_cast<PaneId>(key.ch - U'1');
  } else if (key.is(U'q')) {
    ask_quit();
  } else if (key.is(U'/') && pane(current_).filterable()) {
    Pane& p = pane(current_);
    prompt("Filter: ", p.filter(), [&p](const std::string& text) { p.set_filter(text); });
  } else if (!pane(current_).handle(key) && key.kind == K::kEscape) {
    message_.clear();
  }
}

void App::handle_input(const Key& key) {
  using K = Key::Kind;
  switch (key.kind) {
    case K::kEscape:
      mode_ = Mode::kNormal;
      return;
    case K::kEnter: {
      const std::string text = narrow(input_);
      try {
        mode_ = Mode::kNormal;
        // a copy: the callback may open a new prompt, or throw and leave this one open
        const auto done = input_done_;
        done(text);
      } catch (const Error& e) {
        message(e.what(), true);
        mode_ = Mode::kInput;
      }
      return;
    }
    case K::kBackspace:
      if (!input_.empty()) input_.pop_back();
      return;
    case K::kChar:
      input_.push_back(static_cast<wchar_t>(key.ch));
      return;
    default:
      return;
  }
}

void App::draw(Canvas& c) {
  for (int y = 0; y < c.rows(); ++y)
    c.fill(y, 0, c.cols(), kPlain);
  if (c.rows() < kMinRows || c.cols() < kMinCols) {
    const std::string need = fmt::format("terminal too small: {}x{}, need {}x{}", c.cols(),
                                         c.rows(), kMinCols, kMinRows);
    c.put(c.rows() / 2, std::max(0, (c.cols() - display_width(need)) / 2), need, kBold);
    return;
  }
  draw_title(c);
  pane(current_).draw(c, 1, c.rows() - 3);
  draw_status(c);
  draw_keys(c);
  if (mode_ == Mode::kHelp) draw_help(c);
  if (mode_ == Mode::kConfirmQuit) {
    draw_dialog(
        c, {"A campaign is running.", "", "Quit and stop it after the trials in progress? (y/n)"});
  }
  if (mode_ == Mode::kQuitting && runner_->running()) {
    draw_dialog(c, {"Stopping the campaign after the trials in progress...", "",
                    "Nothing finished is lost; run it again later to resume."});
  }
}

void App::draw_title(Canvas& c) {
  c.fill(0, 0, c.cols(), kTabStyle);
  int x = c.put(0, 0, " graspctl console ", kTitleStyle);
  for (int i = 0; i < kPaneCount; ++i) {
    const std::string tab = fmt::format(" {} {} ", i + 1, pane(static_cast<PaneId>(i)).title());
    x = c.put(0, x + 1, tab, i == current_ ? kActiveTab : kTabStyle);
  }
  std::string right = config_.db_label;
  if (runner_->running()) {
    const auto p = runner_->progress.get();
    right = fmt::format("{} {} {}/{}  {}", runner_->stopping() ? "stopping" : "running",
                        p->campaign, p->done, p->total, right);
  }
  const int w = display_width(right) + 1;
  if (c.cols() - w > x + 1) c.put(0, c.cols() - w, right, kTabStyle);
}

void App::draw_status(Canvas& c) {
  const int y = c.rows() - 2;
  if (mode_ == Mode::kInput) {
    const int x = c.put(y, 0, input_question_, kBold);
    const std::string text = narrow(input_);
    const int end = c.put(y, x, text, kPlain);
    c.put(y, end, "_", kKeyName);
    if (!message_.empty() && message_error_) {
      c.put(y, std::max(end + 3, c.cols() / 2), message_, kError);
    }
    return;
  }
  if (!message_.empty()) c.put(y, 0, message_, message_error_ ? kError : kPlain);
  if (runner_->running() && message_.empty()) {
    const auto p = runner_->progress.get();
    c.put(y, 0,
          fmt::format("{} campaign {}: {} of {} trials stored",
                      runner_->stopping() ? "Stopping" : "Running", p->campaign, p->done, p->total),
          kRunning);
  }
}

void App::draw_keys(Canvas& c) {
  const int y = c.rows() - 1;
  std::vector<KeyHint> keys{{"F1", "Help"}, {"Tab", "Pane"}};
  if (pane(current_).filterable()) keys.push_back({"/", "Filter"});
  for (KeyHint& h : pane(current_).hints())
    keys.push_back(std::move(h));
  keys.push_back({"q", "Quit"});
  int x = 0;
  for (const KeyHint& h : keys) {
    x = c.put(y, x, h.key, kKeyName);
    x = c.put(y, x, h.label + " ", kKeyLabel);
  }
  c.fill(y, x, c.cols() - x, kKeyLabel);
}

void App::draw_dialog(Canvas& c, const std::vector<std::string>& lines) {
  int width = 0;
  for (const std::string& l : lines)
    width = std::max(width, display_width(l));
  width = std::min(width + 4, c.cols());
  const int height = static_cast<int>(lines.size()) + 2;
  const int top = std::max(1, (c.rows() - height) / 2);
  const int left = std::max(0, (c.cols() - width) / 2);
  for (int i = 0; i < height; ++i)
    c.fill(top + i, left, width, kDialog);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    c.put(top + 1 + static_cast<int>(i), left + 2, fit(lines[i], width - 4), kDialog);
  }
}

void App::draw_help(Canvas& c) {
  std::vector<std::string> lines{
      "graspctl console: keys",
      "",
      "  F1, ?          this help (any key closes it)",
      "  Tab, Shift-Tab next, previous pane; 1-4 a pane directly",
      "  arrows, PgUp, PgDn, Home, End   move and scroll",
      "  /              filter the pane (Enter applies, Esc cancels)",
      "  q              quit (asks first while a campaign runs)",
      "",
      fmt::format("{} pane:", pane(current_).title()),
  };
  for (const KeyHint& h : pane(current_).help()) {
    lines.push_back(fmt::format("  {:<14} {}", h.key, h.label));
  }
  lines.push_back("");
  lines.push_back("Log file: " + log_.path().string());
  int width = 0;
  for (const std::string& l : lines)
    width = std::max(width, display_width(l));
  width = std::min(width + 4, c.cols() - 2);
  const int height = std::min(static_cast<int>(lines.size()) + 2, c.rows() - 2);
  const int top = std::max(1, (c.rows() - height) / 2);
  const int left = std::max(0, (c.cols() - width) / 2);
  const Style box{ColorPair::kDefault, false, true};
  for (int i = 0; i < height; ++i)
    c.fill(top + i, left, width, box);
  for (int i = 0; i + 2 < height && i < static_cast<int>(lines.size()); ++i) {
    c.put(top + 1 + i, left + 2, fit(lines[static_cast<std::size_t>(i)], width - 4), box);
  }
}

void App::run(Terminal& terminal) {
  CursesCanvas canvas;
  log_.write(fmt::format("console started, pid {}, database {}", getpid(), config_.db_label));
  while (!done()) {
    if (const int sig = Terminal::pending_signal(); sig != 0 && mode_ != Mode::kQuitting) {
      on_signal(sig);
    }
    draw(canvas);
    terminal.present();
    // a short timeout: the screen follows the workers' snapshots about ten times a second
    handle(terminal.read_key(100));
  }
  log_.write("console ended");
}

}  // namespace graspctl::tui
