#include "drivers/virtual_bus.hpp"

#include <algorithm>
#include <chrono>

namespace graspctl::can {

const char* to_string(IoStatus status) noexcept {
  switch (status) {
    case IoStatus::kOk:
      return "ok";
    case IoStatus::kTimeout:
      return "timeout";
    case IoStatus::kError:
      return "error";
  }
  return "unknown";
}

VirtualBus::VirtualBus(Clock& clock, std::size_t queue_capacity)
    : clock_(clock), capacity_(std::max<std::size_t>(queue_capacity, 1)) {}

VirtualBus::~VirtualBus() = default;

std::unique_ptr<VirtualEndpoint> VirtualBus::connect(std::vector<Filter> filters,
                                                     bool receive_errors) {
  std::unique_ptr<VirtualEndpoint> e(
      new VirtualEndpoint(*this, std::move(filters), receive_errors));
  const std::lock_guard lock(mutex_);
  endpoints_.push_back(e.get());
  return e;
}

void VirtualBus::detach(VirtualEndpoint* endpoint) noexcept {
  const std::lock_guard lock(mutex_);
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), endpoint), endpoints_.end());
}

void VirtualBus::inject(const Frame& frame) noexcept {
  deliver(nullptr, frame);
}

void VirtualBus::deliver(const VirtualEndpoint* from, const Frame& frame) noexcept {
  {
    const std::lock_guard lock(mutex_);
    for (VirtualEndpoint* e : endpoints_) {
      if (e == from || !e->accepts(frame)) continue;
      if (e->count_ == e->queue_.size()) {
        ++e->dropped_;
        continue;
      }
      e->queue_[(e->head_ + e->count_) % e->queue_.size()] = frame;
      ++e->count_;
    }
  }
  arrived_.notify_all();
}

VirtualEndpoint::VirtualEndpoint(VirtualBus& bus, std::vector<Filter> filters, bool receive_errors)
    : bus_(bus),
      filters_(std::move(filters)),
      receive_errors_(receive_errors),
      queue_(bus.capacity_) {}

VirtualEndpoint::~VirtualEndpoint() {
  bus_.detach(this);
}

bool VirtualEndpoint::accepts(const Frame& frame) const noexcept {
  if (frame.error) return receive_errors_;
  if (filters_.empty()) return true;
  return std::any_of(filters_.begin(), filters_.end(),
                     [&](const Filter& f) { return (frame.id & f.mask) == (f.id & f.mask); });
}

IoStatus VirtualEndpoint::send(const Frame& frame, double /*timeout*/) noexcept {
  if (frame.len > (frame.fd ? kMaxFdPayload : kMaxClassicPayload) ||
      (frame.fd && !is_valid_fd_length(frame.len))) {
    return IoStatus::kError;
  }
  bus_.deliver(this, frame);
  return IoStatus::kOk;
}

IoStatus VirtualEndpoint::receive(Frame& out, double timeout) noexcept {
  std::unique_lock lock(bus_.mutex_);
  if (count_ == 0 && timeout > 0) {
    if (bus_.clock_.is_manual()) {
      // simulated time: the wait costs nothing, the clock jumps to its end
      lock.unlock();
      bus_.clock_.sleep_until(bus_.clock_.now() + timeout);
      lock.lock();
    } else {
      bus_.arrived_.wait_for(lock, std::chrono::duration<double>(timeout),
                             [this] { return count_ > 0; });
    }
  }
  if (count_ == 0) return IoStatus::kTimeout;
  out = queue_[head_];
  head_ = (head_ + 1) % queue_.size();
  --count_;
  return IoStatus::kOk;
}

std::uint64_t VirtualEndpoint::dropped() const noexcept {
  const std::lock_guard lock(bus_.mutex_);
  return dropped_;
}

std::size_t VirtualEndpoint::pending() const noexcept {
  const std::lock_guard lock(bus_.mutex_);
  return count_;
}

}  // namespace graspctl::can
