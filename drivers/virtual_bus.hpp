#pragma once
//! An in-process CAN bus for tests: every frame one endpoint sends reaches every other endpoint
//! whose filters accept it, in order, through a bounded receive queue per endpoint (a full queue
//! drops the frame and counts it, as a kernel socket does). Waiting on a ManualClock advances the
//! clock instead of blocking, so tests of timeouts and watchdogs take no real time.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "drivers/clock.hpp"
#include "drivers/transport.hpp"

namespace graspctl::can {

class VirtualEndpoint;

//! The bus. Endpoints must not outlive it.
class VirtualBus {
 public:
  explicit VirtualBus(Clock& clock, std::size_t queue_capacity = 4096);
  VirtualBus(const VirtualBus&) = delete;
  VirtualBus& operator=(const VirtualBus&) = delete;
  ~VirtualBus();

  //! A new endpoint; filters empty: accept every data frame. Error frames reach it only with
  //! receive_errors.
  std::unique_ptr<VirtualEndpoint> connect(std::vector<Filter> filters = {},
                                           bool receive_errors = true);
  //! Delivers a frame to every endpoint, as if a node not in this process had sent it (an error
  //! frame from the controller, a corrupted frame, a frame of another device).
  void inject(const Frame& frame) noexcept;
  Clock& clock() const noexcept { return clock_; }

 private:
  friend class VirtualEndpoint;
  void deliver(const VirtualEndpoint* from, const Frame& frame) noexcept;
  void detach(VirtualEndpoint* endpoint) noexcept;

  Clock& clock_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<VirtualEndpoint*> endpoints_;
};

//! One node's connection to a VirtualBus.
class VirtualEndpoint final : public Transport {
 public:
  ~VirtualEndpoint() override;
  IoStatus send(const Frame& frame, double timeout = 0.0) noexcept override;
  IoStatus receive(Frame& out, double timeout) noexcept override;
  std::uint64_t dropped() const noexcept override;
  //! Frames waiting to be received.
  std::size_t pending() const noexcept;

 private:
  friend class VirtualBus;
  VirtualEndpoint(VirtualBus& bus, std::vector<Filter> filters, bool receive_errors);
  bool accepts(const Frame& frame) const noexcept;

  VirtualBus& bus_;
  std::vector<Filter> filters_;
  bool receive_errors_;
  std::vector<Frame> queue_;  // ring buffer, sized once
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace graspctl::can
