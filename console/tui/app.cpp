#include "console/tui/app.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <cwchar>
#include <initializer_list>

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

App::App(AppConfig config, Log& log)
    : config_(std::move(config)), log_(log), operator_(config_.operator_name) {
  db_ = std::make_unique<DbWorker>(config_.data, log_, config_.poll);
  runner_ = std::make_unique<RunWorker>(config_.run, log_);
  panes_.push_back(std::make_unique<CampaignsPane>(*this));
  panes_.push_back(std::make_unique<LivePane>(*this));
  panes_.push_back(std::make_unique<MapPane>(*this));
  panes_.push_back(std::make_unique<QueryPane>(*this));
  const std::string log_note =
      config_.log_elsewhere.empty() ? "" : " The log is " + config_.log_elsewhere + ".";
  if (!config_.read_only.empty()) {
    message("Read-only database: " + config_.read_only +
                ". Running and creating campaigns (r, n) is disabled." + log_note,
            true);
  } else if (!log_note.empty()) {
    message(log_note.substr(1));
  }
}

std::string App::run_failure(const std::string& campaign) const {
  const auto it = failures_.find(campaign);
  return it == failures_.end() ? std::string() : it->second;
}

bool App::refuse_write(const std::string& action) {
  if (config_.read_only.empty()) return false;
  message(fmt::format("Cannot {}: the database is read-only ({}).", action, config_.read_only),
          true);
  return true;
}

namespace {

// what runs, for messages: "Campaign demo", "Preset foo", "Single trial"
std::string run_label(const RunProgress& p) {
  std::string out =
      p.campaign.empty() || p.campaign == "single trial" ? p.what : "campaign " + p.campaign;
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

std::string run_status(const RunProgress& p, bool stopping) {
  if (p.campaign == "single trial") {
    return stopping ? "Stopping the single trial..." : "Single trial running.";
  }
  if (!p.started) return fmt::format("Starting {}: checking and storing its plan...", p.what);
  return fmt::format("{} campaign {}: {} of {} trials stored (this run: {})",
                     stopping ? "Stopping" : "Running", p.campaign, p.done, p.total,
                     p.successes + p.failures + p.errors);
}

}  // namespace

std::string plural(int n, std::string_view one, std::string_view many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

void App::sync_run() {
  const std::uint64_t v = runner_->progress.version();
  if (v == run_seen_) return;
  run_seen_ = v;
  const auto p = runner_->progress.get();
  const bool single = p->campaign == "single trial";
  if (p->finished) {
    start_shown_ = false;
    if (!p->error.empty()) {
      if (!p->campaign.empty() && !single) failures_[p->campaign] = p->error;
      message(fmt::format("{} failed: {}", run_label(*p), p->error), true);
    } else if (single) {
      message(fmt::format("Single trial {} (not stored).", p->stopped ? "stopped" : "finished"));
    } else {
      failures_.erase(p->campaign);
      message(fmt::format("{} {}: {} of {} trials stored.", run_label(*p),
                          p->stopped ? "stopped" : "finished", p->done, p->total));
    }
  } else if (p->started && !start_shown_) {
    start_shown_ = true;
    // the campaign that runs is the one the map and query panes show, and the list's cursor
    if (!single) {
      select_campaign(p->campaign);
      static_cast<CampaignsPane&>(pane(kCampaigns)).follow(p->campaign);
    }
    // the status line now shows the run as it goes (run_status), from the counts the title and
    // the campaign's row show: no message holds a count that would go stale
    message_.clear();
  }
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
  message_until_ = error ? std::chrono::steady_clock::time_point::max()
                         : std::chrono::steady_clock::now() + config_.message_life;
  ++message_count_;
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
                 std::function<void(const std::string&)> done, PromptOptions options) {
  input_question_ = std::move(question);
  input_.start(std::move(initial), history_.of(options.history), options.candidates);
  input_options_ = std::move(options);
  input_done_ = std::move(done);
  input_messages_ = message_count_;
  mode_ = Mode::kInput;
}

std::string App::last_entry(const std::string& history) const {
  const std::vector<std::string> entries = history_.of(history);
  return entries.empty() ? std::string() : entries.back();
}

void App::write_or_ask(const std::string& path, std::function<void()> write) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    write();
    return;
  }
  choose({path + " exists already.", "Replace it?"},
         {{U'y', "replace it", std::move(write)},
          {U'n', "keep it", [this, path] { message("Kept " + path + "; nothing written."); }}});
}

void App::choose(std::vector<std::string> lines, std::vector<Choice> choices) {
  choice_lines_ = std::move(lines);
  choices_ = std::move(choices);
  mode_ = Mode::kChoice;
}

void App::handle_choice(const Key& key) {
  if (key.kind == Key::Kind::kEscape) {
    mode_ = Mode::kNormal;
    return;
  }
  for (const Choice& c : choices_) {
    if (key.is(c.key)) {
      mode_ = Mode::kNormal;
      const auto action = c.action;  // a copy: the action may open another dialog
      try {
        action();
      } catch (const Error& e) {
        message(e.what(), true);
      }
      return;
    }
  }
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
  ended_by_signal_ = sig;
  log_.write(
      fmt::format("signal {} received: stopping after the trials in progress and ending", sig));
  runner_->abandon();
  mode_ = Mode::kQuitting;
}

std::string App::signal_report() const {
  const auto p = runner_->progress.get();
  std::string work = "nothing was running";
  if (p->campaign == "single trial") {
    work = "the single trial was stopped (not stored)";
  } else if (!p->campaign.empty()) {
    work = fmt::format("campaign {}: {} of {} trials stored{}", p->campaign, p->done, p->total,
                       p->done < p->total ? "; run it again to resume" : "");
  }
  return fmt::format("graspctl: the console ended by signal {} ({}); {}", ended_by_signal_,
                     strsignal(ended_by_signal_), work);
}

void App::emergency_stop() {
  // the flag first: the trial reads it at the top of its next control cycle
  const bool running = runner_->running();
  runner_->emergency_stop();
  const auto p = runner_->progress.get();
  estop_banner_ = true;
  estop_running_ = running;
  if (!running) {
    estop_what_ = "Nothing was running.";
  } else if (p->real_hand) {
    estop_what_ = fmt::format(
        "Campaign {}: the hand is stopped at once; its trial ends as an error (emergency_stop) "
        "and the campaign stops.",
        p->campaign);
  } else {
    estop_what_ = p->campaign == "single trial"
                      ? std::string("The single trial stops at once.")
                      : fmt::format("Campaign {} stops after the trials in progress.", p->campaign);
  }
  log_.write("EMERGENCY STOP (F12): " + estop_what_);
  message_.clear();  // what the status line said before no longer holds
}

void App::ask_operator() {
  const char* user = std::getenv("USER");
  prompt("Operator name (asked once per session): ", user != nullptr ? user : "",
         [this](const std::string& text) {
           const auto first = text.find_first_not_of(' ');
           if (first == std::string::npos) {
             throw ConfigError("type the operator's name: it is stored with every verdict");
           }
           operator_ = text.substr(first, text.find_last_not_of(' ') - first + 1);
           log_.write("operator: " + operator_);
           message("Operator " + operator_ + ". Place the object, then press Enter.");
         });
}

bool App::open_form() {
  ConsoleGuide& g = runner_->guide();
  if (!runner_->running() || g.stage() != GuideStage::kJudge || g.number() != form_.number()) {
    return false;
  }
  mode_ = Mode::kForm;
  form_pending_ = false;
  return true;
}

void App::sync_guide() {
  ConsoleGuide& g = runner_->guide();
  const GuideStage stage = g.stage();
  const std::uint64_t number = g.number();
  if (runner_->running() && stage != GuideStage::kIdle && number != guide_seen_) {
    guide_seen_ = number;
    guide_ = g.request();
    if (guide_.stage == GuideStage::kPlace) {
      show(kLive);
      message("Place the object as shown, then press Enter to run the trial.");
      if (operator_.empty() && mode_ == Mode::kNormal) ask_operator();
    } else if (guide_.stage == GuideStage::kJudge) {
      form_ = VerdictForm(guide_.number, guide_.spec, guide_.measured);
      form_pending_ = true;
    }
  }
  // the trial no longer waits for this verdict (stopped, emergency stop): the form goes
  const bool awaited =
      runner_->running() && stage == GuideStage::kJudge && number == form_.number();
  if (!awaited) {
    form_pending_ = false;
    if (mode_ == Mode::kForm) mode_ = Mode::kNormal;
  }
  if (form_pending_ && mode_ == Mode::kNormal) {
    show(kLive);
    open_form();
  }
}

void App::handle_form(const Key& key) {
  if (key.kind == Key::Kind::kEscape) {
    mode_ = Mode::kNormal;
    message("The hand holds the grasp until you judge it: Enter in the Live pane opens the form.");
    return;
  }
  try {
    if (!form_.handle(key)) return;
    const Verdict v = form_.verdict(operator_);
    runner_->guide().give_verdict(form_.number(), v);
    mode_ = Mode::kNormal;
    const std::string text =
        fmt::format("{}{}{}", to_string(v.outcome), v.reason.empty() ? "" : " (" + v.reason + ")",
                    v.note.empty() ? "" : ", note: " + v.note);
    log_.write(fmt::format("verdict by {}: {}", operator_, text));
    message("Verdict " + text + ": the hand releases the object and the trial is stored.");
  } catch (const Error& e) {
    message(e.what(), true);
  }
}

void App::handle(const Key& key) {
  using K = Key::Kind;
  if (key.kind == K::kNone || key.kind == K::kResize) return;
  // the emergency stop works in every mode, before anything else looks at the key
  if (key.kind == K::kF12) {
    emergency_stop();
    return;
  }
  if (estop_banner_) {
    if (key.kind == K::kEnter) {
      estop_banner_ = false;
      log_.write("emergency stop acknowledged");
      message(runner_->running() ? "Emergency stop acknowledged; the work is still stopping."
                                 : "Emergency stop acknowledged.");
    }
    return;
  }
  // a screen too small to show anything takes no key but F12 and the banner's Enter: nothing
  // acts unseen
  if (too_small_) return;
  switch (mode_) {
    case Mode::kQuitting:
      return;
    case Mode::kHelp:
      // Up, Down, PgUp, PgDn scroll; any other key closes the help
      if (key.kind == K::kUp || key.kind == K::kDown) {
        help_top_ += key.kind == K::kUp ? -1 : 1;
      } else if (key.kind == K::kPageUp || key.kind == K::kPageDown) {
        help_top_ += key.kind == K::kPageUp ? -10 : 10;
      } else {
        mode_ = Mode::kNormal;
      }
      return;
    case Mode::kConfirmQuit:
      if (key.is(U'y') || key.is(U'Y')) {
        log_.write("quit confirmed: stopping the campaign after the trials in progress");
        runner_->abandon();
        mode_ = Mode::kQuitting;
      } else {
        mode_ = Mode::kNormal;
      }
      return;
    case Mode::kInput:
      handle_input(key);
      return;
    case Mode::kChoice:
      handle_choice(key);
      return;
    case Mode::kForm:
      handle_form(key);
      return;
    case Mode::kNormal:
      break;
  }
  if (key.kind == K::kF1 || key.is(U'?')) {
    mode_ = Mode::kHelp;
    help_top_ = 0;
  } else if (key.kind == K::kTab) {
    current_ = static_cast<PaneId>((current_ + 1) % kPaneCount);
  } else if (key.kind == K::kBackTab) {
    current_ = static_cast<PaneId>((current_ + kPaneCount - 1) % kPaneCount);
  } else if (key.kind == K::kChar && key.ch >= U'1' && key.ch < U'1' + kPaneCount) {
    current_ = static_cast<PaneId>(key.ch - U'1');
  } else if (key.is(U'q') || key.kind == K::kF10) {
    ask_quit();
  } else if (key.kind == K::kF6) {
    pane(current_).handle(Key::character(U'o'));
  } else if ((key.is(U'/') || key.kind == K::kF3 || key.kind == K::kF4) &&
             pane(current_).filterable()) {
    Pane& p = pane(current_);
    // a new filter each time; Up recalls the earlier ones
    prompt(
        "Filter: ", "", [&p](const std::string& text) { p.set_filter(text); },
        PromptOptions{"filter " + p.title(), {}, {}});
  } else if (!pane(current_).handle(key) && key.kind == K::kEscape) {
    message_.clear();
  }
}

void App::handle_input(const Key& key) {
  using K = Key::Kind;
  if (input_.handle(key)) return;
  if (key.kind == K::kEscape) {
    mode_ = Mode::kNormal;
    // an error about what was typed goes with the prompt
    if (message_error_ && message_count_ > input_messages_) message_.clear();
  } else if (key.kind == K::kEnter) {
    const std::string text = input_.text();
    history_.add(input_options_.history, text);
    try {
      mode_ = Mode::kNormal;
      // a copy: the callback may open a new prompt, or throw and leave this one open
      const auto done = input_done_;
      const std::uint64_t before = message_count_;
      done(text);
      // accepted: an error about an earlier try of this prompt no longer holds
      if (message_count_ == before && message_error_) message_.clear();
    } catch (const Error& e) {
      message(e.what(), true);
      mode_ = Mode::kInput;
    }
  }
}

void App::draw(Canvas& c) {
  // a job of the database worker finished (a map written): say how it went
  if (const std::uint64_t v = db_->jobs.version(); v != jobs_seen_) {
    jobs_seen_ = v;
    const auto job = db_->jobs.get();
    message(job->message, job->error);
  }
  sync_run();
  sync_guide();
  for (int y = 0; y < c.rows(); ++y)
    c.fill(y, 0, c.cols(), kPlain);
  too_small_ = c.rows() < kMinRows || c.cols() < kMinCols;
  if (too_small_) {
    const std::string need = fmt::format("terminal too small: {}x{}, need {}x{} (keys wait)",
                                         c.cols(), c.rows(), kMinCols, kMinRows);
    c.put(c.rows() / 2, std::max(0, (c.cols() - display_width(need)) / 2), need, kBold);
    // even here the emergency stop shows until it is acknowledged
    if (estop_banner_) {
      c.fill(0, 0, c.cols(), Style{ColorPair::kAlert, true});
      c.put(0, 0, fit("EMERGENCY STOP (F12): Enter acknowledges", c.cols()),
            Style{ColorPair::kAlert, true});
    }
    return;
  }
  draw_title(c);
  // the emergency-stop banner above the status line, the pane (the map, the live view) above it
  int pane_height = c.rows() - 3;
  int banner_height = 0;
  if (estop_banner_) {
    banner_height = std::min(static_cast<int>(banner_lines(c.cols()).size()) + 2, pane_height - 3);
    pane_height -= banner_height;
  }
  pane(current_).draw(c, 1, pane_height);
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
  if (mode_ == Mode::kChoice) {
    std::vector<std::string> lines = choice_lines_;
    std::string keys;
    for (const Choice& ch : choices_)
      keys += narrow(std::wstring(1, static_cast<wchar_t>(ch.key))) + ": " + ch.label + "   ";
    lines.emplace_back("");
    lines.push_back(keys + "Esc: cancel");
    draw_dialog(c, lines);
  }
  if (mode_ == Mode::kForm) form_.draw(c, operator_);
  if (estop_banner_) draw_banner(c, 1 + pane_height, banner_height);
}

namespace {

// words in lines of at most width columns, sep between them (a word longer than a line is cut)
std::vector<std::string> wrap(const std::vector<std::string>& words, int width,
                              const std::string& sep = " ") {
  std::vector<std::string> lines;
  std::string line;
  for (const std::string& w : words) {
    if (!line.empty() && display_width(line) + display_width(sep) + display_width(w) > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : sep) + w;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

std::vector<std::string> App::banner_lines(int width) const {
  // what was stopped, as it is now: once the work has ended, how it ended
  std::string what = estop_what_;
  if (estop_running_ && !runner_->running()) {
    const auto p = runner_->progress.get();
    what = p->campaign == "single trial"
               ? std::string("The single trial has stopped.")
               : fmt::format("Campaign {} has stopped: {} of {} trials stored.", p->campaign,
                             p->done, p->total);
  }
  std::vector<std::string> lines{"EMERGENCY STOP (F12)"};
  for (const std::string& l : wrap_text(what, width - 4))
    lines.push_back(l);
  lines.emplace_back("Check the hand and the object, then press Enter.");
  return lines;
}

void App::draw_banner(Canvas& c, int top, int height) {
  constexpr Style kBanner{ColorPair::kAlert, true};
  const std::vector<std::string> lines = banner_lines(c.cols());
  for (int i = 0; i < height; ++i)
    c.fill(top + i, 0, c.cols(), kBanner);
  for (std::size_t i = 0; i < lines.size() && static_cast<int>(i) + 1 < height; ++i) {
    const int w = std::min(display_width(lines[i]), c.cols() - 2);
    c.put(top + 1 + static_cast<int>(i), std::max(1, (c.cols() - w) / 2), fit(lines[i], w),
          kBanner);
  }
}

void App::draw_title(Canvas& c) {
  c.fill(0, 0, c.cols(), kTabStyle);
  // a narrow screen keeps its top line for the tabs and the work that runs
  int x = c.cols() >= 100 ? c.put(0, 0, " graspctl console ", kTitleStyle) : 0;
  for (int i = 0; i < kPaneCount; ++i) {
    const std::string tab = fmt::format(" {} {} ", i + 1, pane(static_cast<PaneId>(i)).title());
    x = c.put(0, x + 1, tab, i == current_ ? kActiveTab : kTabStyle);
  }
  // on the right, as much as fits: the operator, the work that runs, the database
  std::string running;
  if (runner_->running()) {
    const auto p = runner_->progress.get();
    // a single trial is not stored (docs/console.md, Live): no count of stored trials for it
    running = p->campaign == "single trial"
                  ? fmt::format("{} single trial (not stored)",
                                runner_->stopping() ? "stopping" : "running")
                  : fmt::format("{} {} {}/{} stored", runner_->stopping() ? "stopping" : "running",
                                p->campaign, p->done, p->total);
  }
  const std::string who = operator_.empty() ? "" : "operator " + operator_;
  const auto join = [](std::initializer_list<std::string> parts) {
    std::string out;
    for (const std::string& part : parts)
      if (!part.empty()) out += (out.empty() ? "" : "  ") + part;
    return out;
  };
  const std::string db =
      config_.read_only.empty() ? config_.db_label : config_.db_label + " (read-only)";
  for (const std::string& right : {join({who, running, db}), join({who, running}), who}) {
    const int w = display_width(right) + 1;
    if (c.cols() - w > x + 1) {
      c.put(0, c.cols() - w, right, kTabStyle);
      break;
    }
  }
}

void App::draw_status(Canvas& c) {
  const int y = c.rows() - 2;
  if (!message_error_ && std::chrono::steady_clock::now() > message_until_) message_.clear();
  if (mode_ == Mode::kInput) {
    draw_input(c);
    return;
  }
  if (!message_.empty()) {
    // an error longer than the line takes up to two lines above it: its reason must show
    std::vector<std::string> lines{message_};
    if (message_error_ && display_width(message_) > c.cols()) {
      lines = wrap_text(message_, c.cols());
      if (lines.size() > 3) lines.erase(lines.begin() + 3, lines.end());
    }
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const int row = y - static_cast<int>(lines.size() - 1 - i);
      c.fill(row, 0, c.cols(), kPlain);
      c.put(row, 0, lines[i], message_error_ ? kError : kPlain);
    }
  } else if (runner_->running()) {
    const auto p = runner_->progress.get();
    c.put(y, 0, run_status(*p, runner_->stopping()), kRunning);
  }
}

void App::draw_input(Canvas& c) {
  int y = c.rows() - 2;
  // the end of a text too long for the line shows, with the question cut first
  const std::string& text = input_.text();
  const int room = c.cols() - display_width(text) - 2;
  const int x =
      c.put(y, 0, fit(input_question_, std::clamp(room, 0, display_width(input_question_))), kBold);
  const int end = c.put(y, x, text, kPlain);
  c.put(y, end, "_", kKeyName);
  // what is wrong with it: beside it if it fits, else on the line above
  std::string problem;
  if (!message_.empty() && message_error_) problem = message_;
  if (problem.empty() && input_options_.check) problem = input_options_.check(text);
  if (!problem.empty()) {
    const int px = std::max(end + 3, c.cols() / 2);
    if (px + display_width(problem) <= c.cols()) {
      c.put(y, px, problem, kError);
    } else {
      const std::vector<std::string> lines = wrap_text(problem, c.cols());
      for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
        c.fill(--y, 0, c.cols(), kPlain);
        c.put(y, 0, *it, kError);
      }
    }
  }
  // the candidates that fit the text typed, above, in up to three lines
  if (input_options_.candidates.empty()) return;
  const std::vector<std::string> matches = input_.matches();
  std::vector<std::string> words{matches.empty() ? "no match" : "Tab completes:"};
  words.insert(words.end(), matches.begin(), matches.end());
  std::vector<std::string> lines = wrap(words, c.cols() - 2, "  ");
  if (lines.size() > 3) {
    lines.resize(3);
    lines.back() = fit(lines.back(), c.cols() - 6) + " ...";
  }
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    c.fill(--y, 0, c.cols(), kTabStyle);
    c.put(y, 1, *it, kTabStyle);
  }
}

void App::draw_keys(Canvas& c) {
  const int y = c.rows() - 1;
  if (estop_banner_) {
    // the banner takes every key but these two
    int x = c.put(y, 0, "Enter", kKeyName);
    x = c.put(y, x, "Acknowledge ", kKeyLabel);
    x = c.put(y, x, "F12", Style{ColorPair::kAlert, true});
    x = c.put(y, x, "Stop again ", kKeyLabel);
    c.fill(y, x, c.cols() - x, kKeyLabel);
    return;
  }
  std::vector<KeyHint> keys{{"F1", "Help"}, {"F12", "E-STOP"}, {"Tab", "Pane"}};
  if (pane(current_).filterable()) keys.push_back({"/", "Filter"});
  for (KeyHint& h : pane(current_).hints())
    keys.push_back(std::move(h));
  keys.push_back({"q", "Quit"});
  // too many for the width: the pane's keys go from the right, then Tab, / and F1; F12 and q stay
  const auto width = [&keys] {
    int w = 0;
    for (const KeyHint& h : keys)
      w += display_width(h.key) + display_width(h.label) + 1;
    return w;
  };
  while (width() > c.cols() && keys.size() > 2) {
    std::size_t drop = keys.size() - 2;  // the last before q
    while (drop > 0 && keys[drop].key == "F12")
      --drop;
    if (keys[drop].key == "F12") break;
    keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  constexpr Style kDisabled{ColorPair::kKeyLabel, false, false, true};
  int x = 0;
  for (const KeyHint& h : keys) {
    const Style name = h.key == "F12" ? Style{ColorPair::kAlert, true}
                       : h.disabled   ? kDisabled
                                      : kKeyName;
    x = c.put(y, x, h.key, name);
    x = c.put(y, x, h.label + " ", h.disabled ? kDisabled : kKeyLabel);
  }
  c.fill(y, x, c.cols() - x, kKeyLabel);
}

void App::draw_dialog(Canvas& c, const std::vector<std::string>& text) {
  // a line wider than the screen wraps at its words: a dialog's reason must show whole
  std::vector<std::string> lines;
  for (const std::string& l : text) {
    if (display_width(l) <= c.cols() - 4) {
      lines.push_back(l);
      continue;
    }
    for (std::string& part : wrap_text(l, c.cols() - 4))
      lines.push_back(std::move(part));
  }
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

std::vector<std::string> App::help_lines() const {
  const std::vector<KeyHint> global{
      {"F1, ?", "this help (Up/Down scroll, any other key closes it)"},
      {"Tab, Shift-Tab", "next, previous pane; 1-4 a pane directly"},
      {"arrows, PgUp, PgDn", "move and scroll (j, k: down, up in the lists)"},
      {"/", "a new filter for the pane (Enter applies, Esc cancels, Up: earlier ones)"},
      {"Ctrl-U, Ctrl-W", "in a prompt: delete the line, the last word; Tab completes"},
      {"q, F10", "quit (asks first while a campaign runs)"},
      {"F3, F4, F6", "as in htop: search and filter (as /), sort (as o in the query pane)"},
      {"F12", "EMERGENCY STOP: stops the hand at once (every screen, every dialog)"}};
  const std::vector<KeyHint> local = const_cast<App*>(this)->pane(current_).help();
  // one column for the keys of both lists, as wide as the widest key
  int key_w = 0;
  for (const auto* list : {&global, &local})
    for (const KeyHint& h : *list)
      key_w = std::max(key_w, display_width(h.key));
  const auto line = [key_w](const KeyHint& h) { return "  " + fit(h.key, key_w) + "  " + h.label; };
  std::vector<std::string> lines{"graspctl console: keys", ""};
  for (const KeyHint& h : global)
    lines.push_back(line(h));
  lines.emplace_back("");
  lines.push_back(fmt::format("{} pane:", const_cast<App*>(this)->pane(current_).title()));
  for (const KeyHint& h : local)
    lines.push_back(line(h));
  lines.emplace_back("");
  lines.push_back("Log file: " + log_.path().string());
  return lines;
}

void App::draw_help(Canvas& c) {
  const std::vector<std::string> lines = help_lines();
  int width = 0;
  for (const std::string& l : lines)
    width = std::max(width, display_width(l));
  width = std::min(width + 4, c.cols() - 2);
  const int height = std::min(static_cast<int>(lines.size()) + 2, c.rows() - 2);
  const int shown = height - 2;
  const int n = static_cast<int>(lines.size());
  help_top_ = std::clamp(help_top_, 0, std::max(0, n - shown));
  const int top = std::max(1, (c.rows() - height) / 2);
  const int left = std::max(0, (c.cols() - width) / 2);
  const Style box{ColorPair::kDefault, false, true};
  for (int i = 0; i < height; ++i)
    c.fill(top + i, left, width, box);
  for (int i = 0; i < shown && help_top_ + i < n; ++i) {
    c.put(top + 1 + i, left + 2,
          fit(lines[static_cast<std::size_t>(help_top_) + static_cast<std::size_t>(i)], width - 4),
          box);
  }
  // where the window is, when it does not show every line
  if (shown < n) {
    const std::string where =
        fmt::format(" {}-{} of {}, Up/Down ", help_top_ + 1, std::min(n, help_top_ + shown), n);
    c.put(top + height - 1, left + std::max(0, width - display_width(where) - 1),
          fit(where, width - 2), Style{ColorPair::kDefault, true, true});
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
    // a short timeout: the screen follows what the workers publish about ten times a second
    handle(terminal.read_key(100));
  }
  log_.write("console ended");
}

}  // namespace graspctl::tui
