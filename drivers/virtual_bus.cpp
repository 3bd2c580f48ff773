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
    : core_(std::make_shared<detail::BusCore>(clock, std::max<std::size_t>(queue_capacity, 1))) {}

VirtualBus::~VirtualBus() {
  {
    const std::lock_guard lock(core_->mutex);
    core_->open = false;
    core_->endpoints.clear();
  }
  core_->arrived.notify_all();
}

std::unique_ptr<VirtualEndpoint> VirtualBus::connect(std::vector<Filter> filters,
                                                     bool receive_errors) {
  std::unique_ptr<VirtualEndpoint> e(
      new VirtualEndpoint(core_, std::move(filters), receive_errors));
  const std::lock_guard lock(core_->mutex);
  core_->endpoints.push_back(e.get());
  return e;
}

void VirtualBus::inject(const Frame& frame) noexcept {
  VirtualEndpoint::deliver(*core_, nullptr, frame);
}

void VirtualEndpoint::deliver(detail::BusCore& core, const VirtualEndpoint* from,
                              const Frame& frame) noexcept {
  {
    const std::lock_guard lock(core.mutex);
    for (VirtualEndpoint* e : core.endpoints) {
      if (e == from || !e->accepts(frame)) continue;
      if (e->count_ == e->queue_.size()) {
        ++e->dropped_;
        continue;
      }
      e->queue_[(e->head_ + e->count_) % e->queue_.size()] = frame;
      ++e->count_;
    }
  }
  core.arrived.notify_all();
}

VirtualEndpoint::VirtualEndpoint(std::shared_ptr<detail::BusCore> core, std::vector<Filter> filters,
                                 bool receive_errors)
    : core_(std::move(core)),
      filters_(std::move(filters)),
      receive_errors_(receive_errors),
      queue_(core_->capacity) {}

VirtualEndpoint::~VirtualEndpoint() {
  const std::lock_guard lock(core_->mutex);
  auto& list = core_->endpoints;
  list.erase(std::remove(list.begin(), list.end(), this), list.end());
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
  {
    const std::lock_guard lock(core_->mutex);
    if (!core_->open) return IoStatus::kError;
  }
  deliver(*core_, this, frame);
  return IoStatus::kOk;
}

IoStatus VirtualEndpoint::receive(Frame& out, double timeout) noexcept {
  std::unique_lock lock(core_->mutex);
  if (count_ == 0 && timeout > 0 && core_->open) {
    if (core_->clock.is_manual()) {
      // simulated time: the wait costs nothing, the clock jumps to its end
      lock.unlock();
      core_->clock.sleep_until(core_->clock.now() + timeout);
      lock.lock();
    } else {
      core_->arrived.wait_for(lock, std::chrono::duration<double>(timeout),
                              [this] { return count_ > 0 || !core_->open; });
    }
  }
  if (count_ == 0) return core_->open ? IoStatus::kTimeout : IoStatus::kError;
  out = queue_[head_];
  head_ = (head_ + 1) % queue_.size();
  --count_;
  return IoStatus::kOk;
}

std::uint64_t VirtualEndpoint::dropped() const noexcept {
  const std::lock_guard lock(core_->mutex);
  return dropped_;
}

std::size_t VirtualEndpoint::pending() const noexcept {
  const std::lock_guard lock(core_->mutex);
  return count_;
}

}  // namespace graspctl::can
