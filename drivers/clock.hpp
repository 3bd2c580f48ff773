#pragma once
//! Time for the drivers: a monotonic clock in real use, a clock a test moves by hand.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <thread>

namespace graspctl::can {

//! A source of monotonic time. now() is seconds since an arbitrary origin.
class Clock {
 public:
  virtual ~Clock() = default;
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  //! Current time [s].
  virtual double now() const noexcept = 0;
  //! Waits until time t [s] (returns at once when t has passed).
  virtual void sleep_until(double t) noexcept = 0;
  //! True when waiting on this clock takes no real time (a test clock): transports then advance
  //! it instead of blocking.
  virtual bool is_manual() const noexcept { return false; }
};

//! std::chrono::steady_clock.
class SteadyClock final : public Clock {
 public:
  SteadyClock() : origin_(std::chrono::steady_clock::now()) {}
  double now() const noexcept override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - origin_).count();
  }
  void sleep_until(double t) noexcept override {
    const double dt = t - now();
    if (dt > 0) std::this_thread::sleep_for(std::chrono::duration<double>(dt));
  }

 private:
  std::chrono::steady_clock::time_point origin_;
};

//! A clock that moves only when told: sleeping on it jumps to the wake-up time at once.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(double start = 0.0) : ns_(to_ns(start)) {}
  double now() const noexcept override { return static_cast<double>(ns_.load()) * 1e-9; }
  void sleep_until(double t) noexcept override {
    // rounded up, so that a wait for any time after now always moves the clock
    const auto target = static_cast<std::int64_t>(std::ceil(t * 1e9));
    std::int64_t cur = ns_.load();
    while (target > cur && !ns_.compare_exchange_weak(cur, target)) {
    }
  }
  bool is_manual() const noexcept override { return true; }
  //! Moves time forward by dt [s].
  void advance(double dt) noexcept { ns_.fetch_add(to_ns(dt)); }

 private:
  static std::int64_t to_ns(double t) noexcept { return std::llround(t * 1e9); }
  std::atomic<std::int64_t> ns_;
};

}  // namespace graspctl::can
