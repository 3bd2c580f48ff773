#pragma once
//! A CAN or CAN FD frame as the drivers handle it, independent of the socket API that carries it.

#include <array>
#include <cstdint>

namespace graspctl::can {

//! Largest payload of a CAN FD frame [bytes].
inline constexpr int kMaxFdPayload = 64;
//! Largest payload of a classic CAN frame [bytes].
inline constexpr int kMaxClassicPayload = 8;

//! One frame on the bus. Identifiers are 11-bit standard identifiers; error frames carry the
//! SocketCAN error class bits in id (see linux/can/error.h) and their details in data.
struct Frame {
  std::uint32_t id = 0;  //!< identifier (11 bits), or error class bits
  std::uint8_t len = 0;  //!< payload length [bytes], a valid CAN (FD) length
  bool fd = false;       //!< a CAN FD frame
  bool brs = false;      //!< CAN FD: data phase at the higher bit rate
  bool error = false;    //!< an error frame reported by the controller
  std::array<std::uint8_t, kMaxFdPayload> data{};  //!< payload (len bytes used)
};

//! The smallest valid CAN FD payload length (0-8, 12, 16, 20, 24, 32, 48, 64) holding n bytes;
//! 0 if n is beyond 64.
constexpr int fd_length_for(int n) noexcept {
  if (n < 0) return 0;
  if (n <= 8) return n;
  constexpr int kLengths[] = {12, 16, 20, 24, 32, 48, 64};
  for (int l : kLengths) {
    if (n <= l) return l;
  }
  return 0;
}

//! True when len is a length a CAN FD frame can have.
constexpr bool is_valid_fd_length(int len) noexcept {
  return len >= 0 && fd_length_for(len) == len;
}

}  // namespace graspctl::can
