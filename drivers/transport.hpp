#pragma once
//! The transport under the hand protocol: sends and receives frames, with timeouts. The
//! SocketCAN transport (socketcan.hpp) carries them over a kernel CAN interface, the virtual bus
//! (virtual_bus.hpp) inside one process for tests. Both calls never allocate and never throw.

#include <cstdint>

#include "drivers/can_frame.hpp"

namespace graspctl::can {

//! Result of a transport call.
enum class IoStatus : std::uint8_t {
  kOk = 0,   //!< a frame was sent or received
  kTimeout,  //!< nothing arrived (or could be sent) within the timeout
  kError,    //!< the interface failed (down, gone, or a frame it cannot carry)
};
const char* to_string(IoStatus status) noexcept;

//! An acceptance filter: a frame passes when (frame.id & mask) == (id & mask).
struct Filter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

//! One endpoint on a CAN bus.
class Transport {
 public:
  virtual ~Transport() = default;
  Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  //! Queues a frame for sending; kTimeout when the queue stays full for timeout [s].
  virtual IoStatus send(const Frame& frame, double timeout = 0.0) noexcept = 0;
  //! Takes the next received frame that passes the filters, waiting up to timeout [s]
  //! (0: only what is already there).
  virtual IoStatus receive(Frame& out, double timeout) noexcept = 0;
  //! Frames received but dropped because the receive queue was full (kernel or virtual).
  virtual std::uint64_t dropped() const noexcept { return 0; }
};

}  // namespace graspctl::can
