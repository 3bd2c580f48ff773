#pragma once
//! A value that one thread publishes and others read. Publishing swaps a pointer under a mutex,
//! reading copies the pointer under it: the lock is held for a few instructions only, so the
//! screen never waits for a worker's database or simulation work.

#include <cstdint>
#include <memory>
#include <mutex>

namespace graspctl::tui {

template <typename T>
class Published {
 public:
  Published() : value_(std::make_shared<const T>()) {}

  //! Replaces the value; readers holding the old one keep it until they drop it.
  void publish(T value) {
    auto next = std::make_shared<const T>(std::move(value));
    const std::lock_guard lock(mutex_);
    value_ = std::move(next);
    ++version_;
  }
  //! The latest value (never null).
  std::shared_ptr<const T> get() const {
    const std::lock_guard lock(mutex_);
    return value_;
  }
  //! Counts publications; a reader compares it to see whether anything changed.
  std::uint64_t version() const {
    const std::lock_guard lock(mutex_);
    return version_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const T> value_;
  std::uint64_t version_ = 0;
};

}  // namespace graspctl::tui
