#pragma once
//! The console's side of a real-hand trial: the TrialGuide that the trial thread polls, and what
//! the console's screen reads and answers. The trial thread writes the request (place this object
//! at this offset; judge this grasp) and each cycle's measurements; the screen reads copies of
//! them and sets the answers. The polls read atomics, and the per-cycle copy only tries the lock,
//! so the trial thread never waits for the screen.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "controller/grasp_controller.hpp"
#include "controller/hand_state.hpp"
#include "protocol/trial_types.hpp"
#include "trials/hand_trial.hpp"

namespace graspctl::tui {

//! What the guide waits for.
enum class GuideStage : std::uint8_t {
  kIdle = 0,   //!< no real-hand trial, or one between its requests (closing, releasing)
  kPlace = 1,  //!< the hand is open: the operator places the object and confirms
  kJudge = 2,  //!< the hand holds the grasp: the operator tests it and gives the verdict
};

//! A copy of the guide's request for the screen.
struct GuideRequest {
  GuideStage stage = GuideStage::kIdle;
  std::uint64_t number = 0;  //!< counts requests: a new place or judge request has a new number
  TrialSpec spec;            //!< the trial asked about (the latest one when kIdle)
  TrialResult measured;      //!< in kJudge: the hand's own metrics
};

//! The last control cycle of a real-hand trial, copied as it was (fixed size: no allocation).
struct GuideCycle {
  bool valid = false;  //!< false until the first cycle
  double time = 0.0;   //!< since the start of the trial [s]
  TrialStage stage = TrialStage::kSettle;
  bool has_diagnostics = false;
  HandState state;
  Diagnostics diagnostics;
};

class ConsoleGuide final : public TrialGuide {
 public:
  // the trial thread (TrialGuide)
  void place(const TrialSpec& spec) override;
  GuideAnswer placed() noexcept override;
  void on_cycle(const TrialCycle& cycle) noexcept override;
  void judge(const TrialResult& measured) override;
  GuideAnswer verdict(Verdict& out) noexcept override;

  // the screen
  //! The request now (a copy, taken under the lock for as long as the copy takes).
  GuideRequest request() const;
  GuideStage stage() const noexcept { return stage_.load(std::memory_order_acquire); }
  //! The number of the latest request.
  std::uint64_t number() const noexcept { return number_.load(std::memory_order_acquire); }
  //! The operator placed the object: the trial's next poll of placed() answers kGo. Ignored
  //! unless the guide waits for the placement of request number.
  void confirm_placed(std::uint64_t number);
  //! The operator's verdict: the trial's next poll of verdict() takes it. Ignored unless the
  //! guide waits for the verdict of request number.
  void give_verdict(std::uint64_t number, Verdict verdict);
  //! From now on placed() answers kStop: a trial waiting for its object ends "stopped" (not
  //! stored); one that has closed its fingers still waits for the verdict.
  void stop() noexcept { stop_.store(true, std::memory_order_release); }
  //! From now on every poll answers kStop: a trial waiting for its verdict ends "stopped" too.
  void abandon() noexcept {
    stop();
    abandon_.store(true, std::memory_order_release);
  }
  //! Ready for a new run: no request, no answer, no stop.
  void reset();
  //! A copy of the last cycle (valid false if none came yet).
  GuideCycle last_cycle() const;

 private:
  std::atomic<GuideStage> stage_{GuideStage::kIdle};
  std::atomic<std::uint64_t> number_{0};
  std::atomic<bool> go_{false};             // the placement is confirmed
  std::atomic<bool> verdict_ready_{false};  // verdict_ holds the operator's answer
  std::atomic<bool> stop_{false};
  std::atomic<bool> abandon_{false};
  mutable std::mutex mutex_;  // spec_, measured_, verdict_
  TrialSpec spec_;
  TrialResult measured_;
  Verdict verdict_;
  mutable std::mutex cycle_mutex_;  // cycle_; the trial thread only tries it
  GuideCycle cycle_;
};

}  // namespace graspctl::tui
