#pragma once
//! An in-process CAN bus for tests: every frame one endpoint sends reaches every other endpoint
//! whose filters accept it, in order, through a bounded receive queue per endpoint (a full queue
//! drops the frame and counts it, as a kernel socket does). Waiting on a ManualClock advances the
//! clock instead of blocking, so tests of timeouts and watchdogs take no real time.
//!
//! The bus and its endpoints share the bus's state, so either may be destroyed first: an
//! endpoint of a bus that is gone, like a socket on an interface that went away, still hands out
//! the frames already queued, then fails every call with kError (a waiting receive() wakes up at
//! once).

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

namespace detail {
//! What the bus and its endpoints share: the endpoints, one lock for every queue, and whether
//! the bus still exists.
struct BusCore {
  BusCore(Clock& c, std::size_t cap) : clock(c), capacity(cap) {}
  Clock& clock;
  const std::size_t capacity;
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<VirtualEndpoint*> endpoints;  // those alive and connected, under mutex
  bool open = true;                         // false once the VirtualBus is destroyed
};
}  // namespace detail

//! The bus. The clock must outlive the bus and every call on its endpoints.
class VirtualBus {
 public:
  explicit VirtualBus(Clock& clock, std::size_t queue_capacity = 4096);
  VirtualBus(const VirtualBus&) = delete;
  VirtualBus& operator=(const VirtualBus&) = delete;
  //! Disconnects every endpoint (their later sends and receives fail) and wakes their waits.
  ~VirtualBus();

  //! A new endpoint; filters empty: accept every data frame. Error frames reach it only with
  //! receive_errors.
  std::unique_ptr<VirtualEndpoint> connect(std::vector<Filter> filters = {},
                                           bool receive_errors = true);
  //! Delivers a frame to every endpoint, as if a node not in this process had sent it (an error
  //! frame from the controller, a corrupted frame, a frame of another device).
  void inject(const Frame& frame) noexcept;
  Clock& clock() const noexcept { return core_->clock; }

 private:
  std::shared_ptr<detail::BusCore> core_;
};

//! One node's connection to a VirtualBus.
class VirtualEndpoint final : public Transport {
 public:
  ~VirtualEndpoint() override;
  //! kError when the bus is gone or the frame is not one a CAN (FD) bus can carry.
  IoStatus send(const Frame& frame, double timeout = 0.0) noexcept override;
  //! The next queued frame; kTimeout when none came within timeout, kError when none is queued
  //! and the bus is gone.
  IoStatus receive(Frame& out, double timeout) noexcept override;
  std::uint64_t dropped() const noexcept override;
  //! Frames waiting to be received.
  std::size_t pending() const noexcept;

 private:
  friend class VirtualBus;
  //! Queues frame at every endpoint of core but from that accepts it.
  static void deliver(detail::BusCore& core, const VirtualEndpoint* from,
                      const Frame& frame) noexcept;
  VirtualEndpoint(std::shared_ptr<detail::BusCore> core, std::vector<Filter> filters,
                  bool receive_errors);
  bool accepts(const Frame& frame) const noexcept;

  std::shared_ptr<detail::BusCore> core_;
  std::vector<Filter> filters_;
  bool receive_errors_;
  std::vector<Frame> queue_;  // ring buffer, sized once
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace graspctl::can
