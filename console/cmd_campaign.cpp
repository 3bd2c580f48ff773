// graspctl campaign run|list|show: stores a campaign's plan and runs its unfinished trials on N
// workers (resumable, Ctrl-C stops after the trials in progress), or on a real hand one at a
// time with the operator at the terminal; lists and shows campaigns.
#include <fmt/format.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/db_option.hpp"
#include "console/option_checks.hpp"
#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "sim/trial.hpp"
#include "storage/database.hpp"
#include "storage/text_limits.hpp"
#include "storage/trial_store.hpp"
#include "trials/backend.hpp"
#include "trials/campaign.hpp"
#include "trials/hand_trial.hpp"
#include "trials/runner.hpp"
#include "trials/statistics.hpp"

namespace graspctl {
namespace {

// exit status of a run that Ctrl-C (or SIGTERM) stopped early: 128 + SIGINT, as shells report it
constexpr int kExitInterrupted = 130;

std::atomic<bool> g_stop{false};
// a second Ctrl-C: the simulated trials in progress end at their next cycle, unstored
std::atomic<bool> g_abort{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

// on a real hand: the fingers are closing or squeezing now; the operator has given the go and
// the trial has not yet run a closing cycle (the fingers are about to move); the emergency-stop
// flag of its trial
std::atomic<bool> g_hand_moving{false};
std::atomic<bool> g_closing_ordered{false};
std::atomic<bool> g_emergency_stop{false};

extern "C" void on_stop_signal(int) {
  // Ctrl-C while a real hand's fingers move, or from the go on, stops the hand at once
  if (g_hand_moving.load() || g_closing_ordered.load()) g_emergency_stop.store(true);
  if (!g_stop.exchange(true)) return;
  // a second Ctrl-C ends the trials in progress at once, unstored, and the run closes the
  // database as ever (no -wal or -shm left behind); a third quits there and then
  if (g_abort.exchange(true)) _exit(kExitInterrupted);
}

// installs the stop handlers for SIGINT and SIGTERM and restores the old ones when it goes
class StopSignals {
 public:
  StopSignals() {
    g_stop = false;
    g_abort = false;
    g_hand_moving = false;
    g_closing_ordered = false;
    g_emergency_stop = false;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const auto s = static_cast<long>(std::lround(seconds));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

// a bar with rate and time left on a terminal; plain lines (every 5% or 10 s) otherwise
class ProgressReporter {
 public:
  ProgressReporter(std::ostream& err, bool terminal) : err_(err), terminal_(terminal) {}

  void update(const RunProgress& p) {
    const double fraction = p.planned > 0 ? static_cast<double>(p.done) / p.planned : 1.0;
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth);
      err_ << fmt::format("\r[{}{}] {}/{} {:5.1f}%  {:.2f} trials/s  {} left  ",
                          std::string(filled, '#'), std::string(kWidth - filled, '.'), p.done,
                          p.planned, fraction * 100.0, p.rate, duration_text(p.remaining))
           << std::flush;
      drawn_ = true;
      return;
    }
    const int step = static_cast<int>(fraction * 20.0);
    const bool last = p.done_this_run == p.pending_at_start;
    if (step > last_step_ || p.elapsed - last_time_ >= 10.0 || last) {
      last_step_ = step;
      last_time_ = p.elapsed;
      err_ << fmt::format("progress: {}/{} trials ({:.1f}%), {:.2f} trials/s, {} left\n", p.done,
                          p.planned, fraction * 100.0, p.rate, duration_text(p.remaining))
           << std::flush;
    }
  }
  //! A line of its own between the updates.
  void note(const std::string& line) {
    err_ << (drawn_ ? "\n" : "") << line << "\n" << std::flush;
    drawn_ = false;
  }
  void finish() {
    if (drawn_) err_ << "\n";
    drawn_ = false;
  }

 private:
  std::ostream& err_;
  bool terminal_;
  bool drawn_ = false;
  int last_step_ = -1;
  double last_time_ = 0.0;
};

// the failure reasons an operator may give, as the simulation names them
constexpr const char* kReasons =
    "tipped, slid_out, missed, dropped, not_lifted, tilted, rotated_in_hand, slipping, "
    "pushed_away";

std::string trimmed(const std::string& s) {
  std::size_t a = 0;
  std::size_t b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a])) != 0)
    ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1])) != 0)
    --b;
  return s.substr(a, b - a);
}

// The operator's side of a real-hand campaign on a terminal: plain prompts on err, answers read
// from stdin by a thread of its own, so that the trial's polls (once per control cycle) only load
// what that thread has set. The questions of one verdict may be answered ahead (outcome, reason
// and note typed at once); a line typed while nothing is asked is dropped.
class TerminalGuide final : public TrialGuide {
 public:
  TerminalGuide(std::ostream& err, std::string operator_name, const std::atomic<bool>& stop)
      : err_(err), operator_(std::move(operator_name)), stop_(stop), reader_([this] { read(); }) {}
  TerminalGuide(const TerminalGuide&) = delete;
  TerminalGuide& operator=(const TerminalGuide&) = delete;
  ~TerminalGuide() override {
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    reader_.join();
  }

  //! A line of the run's own (progress), between the prompts.
  void say(const std::string& line) {
    std::lock_guard lock(mutex_);
    err_ << line << std::flush;
  }

  void place(const TrialSpec& spec) override {
    std::lock_guard lock(mutex_);
    ++trial_;
    g_closing_ordered.store(false);
    place_answer_.store(GuideAnswer::kWait);
    err_ << fmt::format(
                "trial {}: {}, {}-finger {} grasp, {}: place the object at x = {:.1f} mm, y = "
                "{:.1f} mm "
                "from its expected place\n  Enter to run the trial, q to stop: ",
                trial_, spec.object, spec.form, to_string(spec.approach), to_string(spec.strategy),
                spec.offset_x * 1e3, spec.offset_y * 1e3)
         << std::flush;
    awaiting_ = Awaiting::kPlace;
    if (closed_) answer_stop();
  }
  GuideAnswer placed() noexcept override {
    // a Ctrl-C after the go is an emergency stop, which the trial ends itself with in its next
    // cycle (stored as an error); before the go it stops the run here, the trial not stored.
    // The handler sets the emergency flag before the stop flag, so seeing the stop means seeing
    // the emergency too.
    if (stop_.load() && !g_emergency_stop.load()) return GuideAnswer::kStop;
    return place_answer_.load(std::memory_order_acquire);
  }
  void on_cycle(const TrialCycle& cycle) noexcept override {
    const bool moving = cycle.stage == TrialStage::kClose || cycle.stage == TrialStage::kSqueeze;
    g_hand_moving.store(moving);
    // the first closing cycle takes over from the go; until then the go alone counts, so that a
    // Ctrl-C between the two is an emergency stop too
    if (moving) g_closing_ordered.store(false);
  }
  void judge(const TrialResult& measured) override {
    std::lock_guard lock(mutex_);
    const TrialMetrics& m = measured.metrics;
    const HandModel& hand = HandModel::default_model();
    std::string forces;
    for (int f : hand.form(measured.spec.form).fingers)
      forces += fmt::format("{}{} {:.2f} N", forces.empty() ? "" : ", ", hand.finger(f).name,
                            m.grasp_force[static_cast<std::size_t>(f)]);
    if (m.first_contact_finger >= 0)
      err_ << fmt::format("  first contact: {} at {:.2f} s; grasp forces: {}\n",
                          hand.finger(m.first_contact_finger).name, m.first_contact_time, forces);
    else
      err_ << "  no finger touched the object\n";
    err_ << "  the hand holds: lift and test the grasp; outcome s(uccess), f(ailure), e(rror), "
            "q to stop: "
         << std::flush;
    verdict_ = Verdict{};
    verdict_.operator_name = operator_;
    verdict_answer_.store(GuideAnswer::kWait);
    awaiting_ = Awaiting::kOutcome;
    if (closed_) answer_stop();
  }
  GuideAnswer verdict(Verdict& out) noexcept override {
    if (stop_.load(std::memory_order_relaxed)) return GuideAnswer::kStop;
    const GuideAnswer a = verdict_answer_.load(std::memory_order_acquire);
    // moved, not copied: the reader no longer touches verdict_ until the next judge()
    if (a == GuideAnswer::kGo) out = std::move(verdict_);
    return a;
  }

 private:
  enum class Awaiting : std::uint8_t { kNothing, kPlace, kOutcome, kReason, kNote };

  // stdin is read with a timeout so that the thread ends with the guide
  void read() {
    std::string pending;
    char buf[256];
    for (;;) {
      {
        std::lock_guard lock(mutex_);
        if (quit_) return;
      }
      pollfd p{STDIN_FILENO, POLLIN, 0};
      const int ready = ::poll(&p, 1, 100);
      if (ready < 0 && errno == EINTR) continue;
      ssize_t n = 0;
      if (ready > 0) {
        n = ::read(STDIN_FILENO, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
          std::lock_guard lock(mutex_);
          closed_ = true;
          if (awaiting_ != Awaiting::kNothing) answer_stop();
          return;
        }
      } else {
        continue;
      }
      pending.append(buf, static_cast<std::size_t>(n));
      for (std::size_t nl = pending.find('\n'); nl != std::string::npos; nl = pending.find('\n')) {
        const std::string line = trimmed(pending.substr(0, nl));
        pending.erase(0, nl + 1);
        std::lock_guard lock(mutex_);
        if (quit_) return;
        // a line typed while no prompt is shown (the fingers moving, the hand opening) answers
        // nothing: a stray Enter must never start the next trial before its object is placed
        if (awaiting_ == Awaiting::kNothing) {
          err_ << "  (ignored: typed while no question was asked)\n" << std::flush;
          continue;
        }
        answer(line);
      }
    }
  }

  // the operator's answer to the prompt shown (mutex_ held)
  void answer(const std::string& line) {
    switch (awaiting_) {
      case Awaiting::kNothing:
        return;
      case Awaiting::kPlace:
        if (line == "q") {
          answer_stop();
        } else if (line.empty()) {
          awaiting_ = Awaiting::kNothing;
          // before the trial can see the go: from here on Ctrl-C is an emergency stop
          g_closing_ordered.store(true);
          err_ << "  running: the fingers close\n" << std::flush;
          place_answer_.store(GuideAnswer::kGo, std::memory_order_release);
        } else {
          err_ << "  Enter to run the trial, q to stop: " << std::flush;
        }
        return;
      case Awaiting::kOutcome:
        if (line == "q") {
          answer_stop();
        } else if (line == "s" || line == "success") {
          verdict_.outcome = Outcome::kSuccess;
          awaiting_ = Awaiting::kNote;
          err_ << "  note (Enter for none): " << std::flush;
        } else if (line == "f" || line == "failure" || line == "e" || line == "error") {
          verdict_.outcome = line[0] == 'f' ? Outcome::kFailure : Outcome::kError;
          awaiting_ = Awaiting::kReason;
          err_ << fmt::format("  reason ({}, or your own word): ", kReasons) << std::flush;
        } else {
          err_ << "  outcome s(uccess), f(ailure), e(rror), q to stop: " << std::flush;
        }
        return;
      case Awaiting::kReason:
        if (line.empty()) {
          err_ << fmt::format("  a failure needs a reason ({}): ", kReasons) << std::flush;
          return;
        }
        if (const std::string problem = text_problem(kReasonLimit, line); !problem.empty()) {
          err_ << fmt::format("  reason: {}; type it again: ", problem) << std::flush;
          return;
        }
        verdict_.reason = line;
        awaiting_ = Awaiting::kNote;
        err_ << "  note (Enter for none): " << std::flush;
        return;
      case Awaiting::kNote:
        if (const std::string problem = text_problem(kNoteLimit, line); !problem.empty()) {
          err_ << fmt::format("  note: {}; type it again (Enter for none): ", problem)
               << std::flush;
          return;
        }
        verdict_.note = line;
        awaiting_ = Awaiting::kNothing;
        err_ << fmt::format("  judged by {}: {}{}; the fingers open\n", operator_,
                            to_string(verdict_.outcome),
                            verdict_.reason.empty() ? "" : " (" + verdict_.reason + ")")
             << std::flush;
        verdict_answer_.store(GuideAnswer::kGo, std::memory_order_release);
        return;
    }
  }

  // stops at whatever prompt is shown (mutex_ held)
  void answer_stop() {
    if (awaiting_ == Awaiting::kPlace)
      place_answer_.store(GuideAnswer::kStop, std::memory_order_release);
    else if (awaiting_ != Awaiting::kNothing)
      verdict_answer_.store(GuideAnswer::kStop, std::memory_order_release);
    awaiting_ = Awaiting::kNothing;
    err_ << "\n  stopping: this trial is not stored\n" << std::flush;
    operator_stopped_ = true;
  }

 public:
  //! True when the operator stopped the run (q, or the end of the input).
  bool operator_stopped() const {
    std::lock_guard lock(mutex_);
    return operator_stopped_;
  }

 private:
  std::ostream& err_;
  std::string operator_;
  const std::atomic<bool>& stop_;
  mutable std::mutex mutex_;  // guards everything below but the atomics, and err_
  Awaiting awaiting_ = Awaiting::kNothing;
  bool quit_ = false;
  bool closed_ = false;
  bool operator_stopped_ = false;
  int trial_ = 0;
  Verdict verdict_;
  std::atomic<GuideAnswer> place_answer_{GuideAnswer::kWait};
  std::atomic<GuideAnswer> verdict_answer_{GuideAnswer::kWait};
  std::thread reader_;  // last: it starts when everything else is ready
};

// who judges the trials: --operator, else the campaign's operator, else $USER
std::string operator_for(const std::string& option, const Campaign& campaign) {
  if (!option.empty()) return option;  // checked by run_command
  if (!campaign.operator_name.empty()) return campaign.operator_name;
  if (const char* user = std::getenv("USER");
      user != nullptr && *user != '\0' && text_problem(kOperatorLimit, user).empty())
    return user;
  return "operator";
}

std::string tally_short(const StrategyTally& t) {
  return fmt::format("{}/{}", t.successes, t.attempts());
}

void run_command(CliContext& ctx, const std::string& file, const std::string& preset,
                 const std::string& db_option, int jobs, bool new_revision,
                 const std::string& operator_option) {
  if (file.empty() == preset.empty())
    throw ConfigError("campaign run: give either a campaign file or --preset NAME (presets: " + [] {
      std::string l;
      for (const auto& n : Campaign::preset_names())
        l += (l.empty() ? "" : ", ") + n;
      return l;
    }() + ")");
  if (jobs < 0) throw ConfigError(fmt::format("--jobs {}: expected 0 (all cores) or more", jobs));
  if (const std::string problem = text_problem(kOperatorLimit, operator_option); !problem.empty())
    throw ConfigError(fmt::format("--operator: {}", problem));
  // everything is checked before the database is touched, so bad input changes no file
  const Campaign campaign = file.empty() ? Campaign::preset(preset) : Campaign::from_file(file);
  check_campaign(campaign);
  const bool real_hand = is_real_hand(campaign.backend);
  std::unique_ptr<TerminalGuide> guide;
  RealHandSetup setup;
  if (real_hand) {
    if (jobs > 1)
      throw ConfigError(fmt::format(
          "--jobs {}: backend '{}' is one hand, which runs one trial at a time (leave --jobs "
          "out or give 1)",
          jobs, campaign.backend));
    if (isatty(STDIN_FILENO) != 1)
      throw ConfigError(fmt::format(
          "campaign '{}' runs on a real hand (backend '{}'): an operator places each object and "
          "judges each trial, so it needs a terminal on stdin; run it from a terminal, or from "
          "the console (graspctl console)",
          campaign.name, campaign.backend));
    guide =
        std::make_unique<TerminalGuide>(ctx.err, operator_for(operator_option, campaign), g_stop);
    setup.guide = guide.get();
    setup.trial.emergency_stop = &g_emergency_stop;
  }
  TrialFunction trial = trial_function(campaign.backend, setup);
  // the simulated trials see the second Ctrl-C (g_abort) and end at their next cycle
  if (campaign.backend == "sim")
    trial = [](const TrialSpec& spec) {
      TrialOptions options;
      options.stop = &g_abort;
      return run_trial(spec, options);
    };
  const std::filesystem::path db_path = resolve_db_path(db_option);

  PreparedCampaign prepared;
  {
    Database db = Database::open(db_path, Database::Mode::kCreate);
    TrialStore store(db);
    prepared = prepare_campaign(store, campaign, new_revision);
    const CampaignProgress p = store.progress(prepared.info.id);
    if (prepared.created)
      ctx.err << fmt::format("campaign {} revision {}: stored the plan of {} trials in {}\n",
                             campaign.name, prepared.info.revision, p.planned, db_path.string());
    else
      ctx.err << fmt::format("campaign {} revision {}: {} of {} trials done, resuming\n",
                             campaign.name, prepared.info.revision, p.done, p.planned);
  }

  const int workers =
      real_hand
          ? 1
          : (jobs > 0 ? jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency())));
  const bool terminal = &ctx.err == &std::cerr && isatty(STDERR_FILENO) == 1;
  ProgressReporter reporter(ctx.err, terminal);
  RunSummary summary;
  {
    StopSignals signals;
    RunOptions options;
    options.jobs = workers;
    options.stop = &g_stop;
    if (guide != nullptr) {
      // between the prompts: one plain line per stored trial
      options.on_progress = [&](const RunProgress& p) {
        const StoredResult& r = *p.last.result;
        guide->say(fmt::format("  stored: {}{} judged by {}; {}/{} trials done\n", r.outcome,
                               r.failure_reason.empty() ? "" : " (" + r.failure_reason + ")",
                               r.judged_by.empty() ? "-" : r.judged_by, p.done, p.planned));
      };
      options.on_notice = [&](const std::string& line) { guide->say(line + "\n"); };
    } else {
      options.on_progress = [&](const RunProgress& p) { reporter.update(p); };
      options.on_notice = [&](const std::string& line) { reporter.note(line); };
    }
    try {
      summary = run_campaign(db_path, prepared.info.id, trial, options);
    } catch (...) {
      reporter.finish();
      throw;
    }
    reporter.finish();
  }
  const bool interrupted = g_stop.load();
  ctx.err << fmt::format("ran {} trials on {} worker{} in {:.1f} s ({:.2f} trials/s)\n",
                         summary.ran, workers, workers == 1 ? "" : "s", summary.elapsed,
                         summary.elapsed > 0 ? summary.ran / summary.elapsed : 0.0);
  if (summary.remaining > 0) {
    // an operator's stop at the guide's prompt is a normal end; Ctrl-C is an interruption
    const bool by_operator = guide != nullptr && guide->operator_stopped() && !interrupted;
    std::string running_elsewhere;
    for (const RunnerRecord& r : summary.others)
      if (r.claims > 0)
        running_elsewhere += fmt::format("; {} runs {} of them", describe(r), r.claims);
    ctx.err << fmt::format(
        "stopped{}: {} of {} trials remain{}; run the same command again to resume\n",
        by_operator ? " by the operator" : "", summary.remaining, summary.planned,
        running_elsewhere);
    ctx.status = by_operator ? kExitOk : kExitInterrupted;
    return;
  }
  Database db = Database::open(db_path, Database::Mode::kReadOnly);
  TrialStore store(db);
  const CampaignProgress p = store.progress(prepared.info.id);
  ctx.out << fmt::format("campaign {} revision {}: all {} trials done", p.campaign.name,
                         p.campaign.revision, p.planned);
  for (const StrategyTally& t : p.strategies)
    ctx.out << fmt::format(", {} {}", t.strategy, tally_short(t));
  ctx.out << "\n";
  ctx.status = kExitOk;
}

nlohmann::json progress_json(const CampaignProgress& p) {
  nlohmann::json j = {{"campaign", p.campaign.name},
                      {"revision", p.campaign.revision},
                      {"label", p.campaign.label},
                      {"backend", p.campaign.backend},
                      {"operator", p.campaign.operator_name},
                      {"created_at", p.campaign.created_at},
                      {"planned", p.planned},
                      {"done", p.done}};
  for (const StrategyTally& t : p.strategies)
    j["strategies"][t.strategy] = {{"planned", t.planned},
                                   {"successes", t.successes},
                                   {"failures", t.failures},
                                   {"errors", t.errors}};
  return j;
}

void list_command(CliContext& ctx, const std::string& db_option, bool json) {
  Database db = Database::open(resolve_db_path(db_option), Database::Mode::kReadOnly);
  TrialStore store(db);
  const auto campaigns = store.list_campaigns();
  if (json) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& p : campaigns)
      all.push_back(progress_json(p));
    ctx.out << all.dump(2) << "\n";
    return;
  }
  if (campaigns.empty()) {
    ctx.out << "no campaigns stored\n";
    return;
  }
  ctx.out << fmt::format("{:<20} {:>3} {:<10} {:>13} {:>10} {:>12}  {}\n", "campaign", "rev",
                         "backend", "done", "adaptive", "non-adaptive", "label");
  for (const auto& p : campaigns) {
    std::string adaptive = "-";
    std::string non_adaptive = "-";
    for (const StrategyTally& t : p.strategies)
      (t.strategy == "adaptive" ? adaptive : non_adaptive) = tally_short(t);
    ctx.out << fmt::format("{:<20} {:>3} {:<10} {:>13} {:>10} {:>12}  {}\n", p.campaign.name,
                           p.campaign.revision, p.campaign.backend,
                           fmt::format("{}/{}", p.done, p.planned), adaptive, non_adaptive,
                           p.campaign.label);
  }
}

void show_command(CliContext& ctx, const std::string& db_option, const std::string& name,
                  std::optional<int> revision, bool json) {
  Database db = Database::open(resolve_db_path(db_option), Database::Mode::kReadOnly);
  TrialStore store(db);
  const CampaignInfo c = store.require_campaign(name, revision);
  const CampaignSummary s = summarize(store, c);
  if (json) {
    nlohmann::json j = progress_json(s.progress);
    j["plan"] = nlohmann::json::parse(c.plan);
    j["summary"] = nlohmann::json::parse(summary_json({s}))[0];
    ctx.out << j.dump(2) << "\n";
    return;
  }
  const nlohmann::json plan = nlohmann::json::parse(c.plan);
  ctx.out << fmt::format("campaign {} revision {} ({})\n", c.name, c.revision, c.created_at);
  if (!c.label.empty()) ctx.out << fmt::format("  label:       {}\n", c.label);
  if (!c.description.empty()) ctx.out << fmt::format("  description: {}\n", c.description);
  if (!c.operator_name.empty()) ctx.out << fmt::format("  operator:    {}\n", c.operator_name);
  ctx.out << fmt::format("  backend:     {}\n", c.backend);
  std::string grasps;
  for (const auto& g : plan["grasps"])
    grasps +=
        fmt::format("{}{} {}-finger {}", grasps.empty() ? "" : ", ", g["object"].get<std::string>(),
                    g["form"].get<int>(), g["approach"].get<std::string>());
  ctx.out << fmt::format("  grasps:      {}\n", grasps);
  std::string strategies;
  for (const auto& st : plan["strategies"])
    strategies += (strategies.empty() ? "" : ", ") + st.get<std::string>();
  ctx.out << fmt::format("  strategies:  {}\n", strategies);
  if (plan.contains("grid")) {
    const auto& g = plan["grid"];
    ctx.out << fmt::format("  grid:        x {} to {} mm, y {} to {} mm, step {} mm\n",
                           g["x_mm"][0].get<double>(), g["x_mm"][1].get<double>(),
                           g["y_mm"][0].get<double>(), g["y_mm"][1].get<double>(),
                           g["step_mm"].get<double>());
  } else {
    const auto& r = plan["random"];
    ctx.out << fmt::format("  random:      {} placements within {} mm\n", r["count"].get<int>(),
                           r["radius_mm"].get<double>());
  }
  ctx.out << fmt::format("  repetitions: {}, base seed {}\n", plan["repetitions"].get<int>(),
                         plan["seed"].get<std::uint64_t>());
  for (const auto& [k, v] : plan["controller"].items())
    ctx.out << fmt::format("  controller:  {} = {}\n", k, v.get<double>());
  if (plan.contains("sweep")) {
    for (const auto& [k, values] : plan["sweep"].items()) {
      std::vector<double> v = values.get<std::vector<double>>();
      ctx.out << fmt::format("  sweep:       {} = {}\n", k, fmt::join(v, ", "));
    }
  }
  const double fraction =
      s.progress.planned > 0 ? 100.0 * s.progress.done / s.progress.planned : 100.0;
  ctx.out << fmt::format("  progress:    {} of {} trials done ({:.1f}%)\n", s.progress.done,
                         s.progress.planned, fraction);
  for (const StrategyTally& t : s.progress.strategies)
    ctx.out << fmt::format("  {:<12} {} successes of {} attempts, {} errors, {} to run\n",
                           t.strategy + ":", t.successes, t.attempts(), t.errors,
                           t.planned - t.done());
  ctx.out << summary_text({s});
}

}  // namespace

void add_campaign_commands(CLI::App& app, CliContext& ctx) {
  auto* campaign = app.add_subcommand("campaign", "Run, list and show trial campaigns");
  campaign->require_subcommand(1);

  auto* run = campaign->add_subcommand(
      "run",
      "Store a campaign's plan, then run its unfinished trials (resumes; Ctrl-C stops "
      "after the trials in progress)");
  auto file = std::make_shared<std::string>();
  auto preset = std::make_shared<std::string>();
  auto db = std::make_shared<std::string>();
  auto jobs = std::make_shared<int>(0);
  auto new_revision = std::make_shared<bool>(false);
  auto operator_name = std::make_shared<std::string>();
  run->add_option("file", *file, "A campaign file (TOML, see docs/campaigns.md)");
  run->add_option("--preset", *preset,
                  "A shipped campaign: demo, paper-fig5, paper-side, "
                  "paper-objects, sweep-example");
  add_db_option(*run, db);
  run->add_option("--jobs,-j", *jobs,
                  "Worker threads (default: all cores; a real hand runs on one)");
  run->add_option("--operator", *operator_name,
                  "Who judges a real-hand campaign's trials (default: the campaign's operator, "
                  "else $USER)");
  run->add_flag("--new-revision", *new_revision,
                "Store a changed plan under an existing name as its next revision");
  run->callback([&ctx, file, preset, db, jobs, new_revision, operator_name] {
    run_command(ctx, *file, *preset, *db, *jobs, *new_revision, *operator_name);
  });

  auto* list = campaign->add_subcommand("list", "Every campaign with its progress and results");
  auto list_db = std::make_shared<std::string>();
  auto list_json = std::make_shared<bool>(false);
  add_db_option(*list, list_db);
  list->add_flag("--json", *list_json, "As JSON");
  list->callback([&ctx, list_db, list_json] {
    list_command(ctx, *list_db, *list_json);
    ctx.status = kExitOk;
  });

  auto* show = campaign->add_subcommand("show", "A campaign's plan, progress and results so far");
  auto show_db = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  auto revision = std::make_shared<int>(0);
  auto show_json = std::make_shared<bool>(false);
  show->add_option("name", *name, "The campaign")->required()->check(not_empty("a campaign name"));
  show->add_option("--revision", *revision, "A revision other than the latest")
      ->check(positive_whole_number());
  add_db_option(*show, show_db);
  show->add_flag("--json", *show_json, "As JSON");
  show->callback([&ctx, show_db, name, revision, show_json] {
    show_command(ctx, *show_db, *name, *revision > 0 ? std::optional<int>(*revision) : std::nullopt,
                 *show_json);
    ctx.status = kExitOk;
  });
}

}  // namespace graspctl
