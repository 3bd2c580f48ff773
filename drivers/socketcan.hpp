#pragma once
//! The SocketCAN transport: a raw CAN socket (CAN FD enabled on request) bound to one kernel
//! interface, with receive filters and an error-frame mask, used non-blocking with poll()
//! timeouts. Opening throws CanError with the reason; send and receive return codes.

#include <cstdint>
#include <string>
#include <vector>

#include "controller/errors.hpp"
#include "drivers/transport.hpp"

namespace graspctl::can {

//! A CAN interface could not be opened or configured; the message says why and what to do.
class CanError : public Error {
 public:
  using Error::Error;
};

//! Owns one file descriptor; closes it once.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) noexcept : fd_(fd) {}
  ~UniqueFd();
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  int get() const noexcept { return fd_; }
  int release() noexcept {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

//! How to open a SocketCAN interface.
struct SocketCanOptions {
  bool fd = true;               //!< enable CAN FD frames (CAN_RAW_FD_FRAMES)
  std::vector<Filter> filters;  //!< receive filters; empty: receive every data frame
  //! error classes to receive as error frames (CAN_RAW_ERR_FILTER); default: controller
  //! problems, bus-off, restarted, tx timeout, protocol errors, no ACK
  std::uint32_t error_mask = 0x0000016DU;
  bool receive_own = false;  //!< receive the frames this socket sends (CAN_RAW_RECV_OWN_MSGS)
};

//! A raw CAN socket bound to one interface.
class SocketCanTransport final : public Transport {
 public:
  //! Opens iface ("can0", "vcan0"); throws CanError naming the interface and the reason.
  SocketCanTransport(const std::string& iface, const SocketCanOptions& options = {});
  IoStatus send(const Frame& frame, double timeout = 0.0) noexcept override;
  IoStatus receive(Frame& out, double timeout) noexcept override;
  std::uint64_t dropped() const noexcept override { return dropped_; }
  const std::string& iface() const noexcept { return iface_; }
  //! The interface's MTU allows CAN FD frames.
  bool fd_capable() const noexcept { return fd_capable_; }
  //! errno of the last failed call (0: none).
  int last_errno() const noexcept { return last_errno_; }

 private:
  std::string iface_;
  UniqueFd socket_;
  bool fd_enabled_ = false;
  bool fd_capable_ = false;
  std::uint64_t dropped_ = 0;
  int last_errno_ = 0;
};

}  // namespace graspctl::can
