#pragma once
//! The operator's side of a real-hand campaign on a terminal (`graspctl campaign run` on a
//! `can:IFACE` or `emulator` backend): the prompts that guide the operator through each trial
//! (place the object, run it, judge it) and the verdict typed at stdin.

#include <fmt/format.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>
#include <utility>

#include "console/stop_signals.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "storage/text_limits.hpp"
#include "trials/hand_trial.hpp"

namespace graspctl {
namespace terminal_guide_detail {

// the failure reasons an operator may give, as the simulation names them
inline constexpr const char* kReasons =
    "tipped, slid_out, missed, dropped, not_lifted, tilted, rotated_in_hand, slipping, "
    "pushed_away";

inline std::string trimmed(const std::string& s) {
  std::size_t a = 0;
  std::size_t b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a])) != 0)
    ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1])) != 0)
    --b;
  return s.substr(a, b - a);
}

}  // namespace terminal_guide_detail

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
    const HandModel& hand = default_hand_model();
    std::string forces;
    for (int f : hand.form(measured.spec.form).fingers)
      forces += fmt::format("{}{} {:.2f} N", forces.empty() ? "" : ", ", hand.finger(f).name,
                            m.grasp_force[static_cast<std::size_t>(f)]);
    if (m.first_contact_finger >= 0)
      err_ << fmt::format("  first contact: {}, {}; grasp forces: {}\n",
                          hand.finger(m.first_contact_finger).name,
                          contact_time_text(m.first_contact_time, 2), forces);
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
  enum class Awaiting : std::uint8_t { kNothing, kPlace, kOutcome, kDisturbance, kReason, kNote };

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
        const std::string line = terminal_guide_detail::trimmed(pending.substr(0, nl));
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
          awaiting_ = Awaiting::kDisturbance;
          err_ << kDisturbancePrompt << std::flush;
        } else if (line == "f" || line == "failure" || line == "e" || line == "error") {
          verdict_.outcome = line[0] == 'f' ? Outcome::kFailure : Outcome::kError;
          awaiting_ = Awaiting::kReason;
          err_ << fmt::format("  reason ({}, or your own word): ", terminal_guide_detail::kReasons)
               << std::flush;
        } else {
          err_ << "  outcome s(uccess), f(ailure), e(rror), q to stop: " << std::flush;
        }
        return;
      case Awaiting::kDisturbance:
        if (line == "h" || line == "held" || line == "l" || line == "lost" || line.empty()) {
          verdict_.manual_disturbance = line.empty() ? -1 : line[0] == 'h' ? 1 : 0;
          awaiting_ = Awaiting::kNote;
          err_ << "  note (Enter for none): " << std::flush;
        } else {
          err_ << kDisturbancePrompt << std::flush;
        }
        return;
      case Awaiting::kReason:
        if (line.empty()) {
          err_ << fmt::format("  a failure needs a reason ({}): ", terminal_guide_detail::kReasons)
               << std::flush;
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

  static constexpr const char* kDisturbancePrompt =
      "  a manual bump or pull of the held grasp: h(eld), l(ost), Enter if not tried: ";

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

}  // namespace graspctl
