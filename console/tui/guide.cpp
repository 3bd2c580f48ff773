#include "console/tui/guide.hpp"

namespace graspctl::tui {

void ConsoleGuide::place(const TrialSpec& spec) {
  const std::lock_guard lock(mutex_);
  spec_ = spec;
  go_.store(false, std::memory_order_relaxed);
  verdict_ready_.store(false, std::memory_order_relaxed);
  number_.fetch_add(1, std::memory_order_relaxed);
  stage_.store(GuideStage::kPlace, std::memory_order_release);
}

GuideAnswer ConsoleGuide::placed() noexcept {
  if (stop_.load(std::memory_order_acquire)) return GuideAnswer::kStop;
  if (!go_.exchange(false, std::memory_order_acq_rel)) return GuideAnswer::kWait;
  stage_.store(GuideStage::kIdle, std::memory_order_release);
  return GuideAnswer::kGo;
}

void ConsoleGuide::on_cycle(const TrialCycle& cycle) noexcept {
  // the screen copies the cycle now and then: if it holds the lock, this cycle is not shown
  const std::unique_lock lock(cycle_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  cycle_.valid = true;
  cycle_.time = cycle.time;
  cycle_.stage = cycle.stage;
  if (cycle.state != nullptr) cycle_.state = *cycle.state;
  cycle_.has_diagnostics = cycle.diagnostics != nullptr;
  if (cycle.diagnostics != nullptr) cycle_.diagnostics = *cycle.diagnostics;
}

void ConsoleGuide::judge(const TrialResult& measured) {
  const std::lock_guard lock(mutex_);
  measured_ = measured;
  verdict_ready_.store(false, std::memory_order_relaxed);
  number_.fetch_add(1, std::memory_order_relaxed);
  stage_.store(GuideStage::kJudge, std::memory_order_release);
}

GuideAnswer ConsoleGuide::verdict(Verdict& out) noexcept {
  if (abandon_.load(std::memory_order_acquire)) return GuideAnswer::kStop;
  if (!verdict_ready_.load(std::memory_order_acquire)) return GuideAnswer::kWait;
  // the screen holds this lock only to copy or set a request: try again next cycle if it does
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return GuideAnswer::kWait;
  out = std::move(verdict_);  // a move: no allocation, no throw
  verdict_ready_.store(false, std::memory_order_relaxed);
  stage_.store(GuideStage::kIdle, std::memory_order_release);
  return GuideAnswer::kGo;
}

GuideRequest ConsoleGuide::request() const {
  const std::lock_guard lock(mutex_);
  GuideRequest r;
  r.stage = stage_.load(std::memory_order_acquire);
  r.number = number_.load(std::memory_order_relaxed);
  r.spec = spec_;
  if (r.stage == GuideStage::kJudge) r.measured = measured_;
  return r;
}

void ConsoleGuide::confirm_placed(std::uint64_t number) {
  const std::lock_guard lock(mutex_);
  if (stage_.load(std::memory_order_acquire) != GuideStage::kPlace ||
      number_.load(std::memory_order_relaxed) != number) {
    return;
  }
  go_.store(true, std::memory_order_release);
}

void ConsoleGuide::give_verdict(std::uint64_t number, Verdict verdict) {
  const std::lock_guard lock(mutex_);
  if (stage_.load(std::memory_order_acquire) != GuideStage::kJudge ||
      number_.load(std::memory_order_relaxed) != number) {
    return;
  }
  verdict_ = std::move(verdict);
  verdict_ready_.store(true, std::memory_order_release);
}

void ConsoleGuide::reset() {
  {
    const std::lock_guard lock(mutex_);
    stage_.store(GuideStage::kIdle, std::memory_order_release);
    go_.store(false, std::memory_order_relaxed);
    verdict_ready_.store(false, std::memory_order_relaxed);
    stop_.store(false, std::memory_order_release);
    abandon_.store(false, std::memory_order_release);
  }
  const std::lock_guard lock(cycle_mutex_);
  cycle_.valid = false;
}

GuideCycle ConsoleGuide::last_cycle() const {
  const std::lock_guard lock(cycle_mutex_);
  return cycle_;
}

}  // namespace graspctl::tui
