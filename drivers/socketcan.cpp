#include "drivers/socketcan.hpp"

#include <fmt/format.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace graspctl::can {

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

namespace {

std::string why(int err) {
  return std::strerror(err);
}

// waits up to timeout [s] for events on fd; ppoll keeps sub-millisecond timeouts exact
int wait_fd(int fd, short events, double timeout, short& revents) noexcept {
  pollfd p{fd, events, 0};
  timespec ts{};
  if (timeout > 0) {
    ts.tv_sec = static_cast<time_t>(timeout);
    ts.tv_nsec = static_cast<long>((timeout - static_cast<double>(ts.tv_sec)) * 1e9);
  }
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  revents = p.revents;
  return r;
}

}  // namespace

SocketCanTransport::SocketCanTransport(const std::string& iface, const SocketCanOptions& options)
    : iface_(iface) {
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    throw CanError(fmt::format("--iface: '{}' is not a network interface name (1 to {} characters)",
                               iface, IFNAMSIZ - 1));
  }
  socket_ = UniqueFd(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (socket_.get() < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT) {
      throw CanError(fmt::format(
          "cannot open CAN interface {}: this kernel has no SocketCAN support (socket(PF_CAN) "
          "failed: {}); load the can and can-raw kernel modules, or use a machine with CAN",
          iface, why(err)));
    }
    throw CanError(
        fmt::format("cannot open CAN interface {}: socket(PF_CAN) failed: {}", iface, why(err)));
  }
  const unsigned index = ::if_nametoindex(iface.c_str());
  if (index == 0) {
    throw CanError(fmt::format(
        "cannot open CAN interface {}: no such interface ({}); see 'ip link'", iface, why(errno)));
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(socket_.get(), SIOCGIFMTU, &ifr) == 0) fd_capable_ = ifr.ifr_mtu == CANFD_MTU;

  if (options.fd) {
    if (!fd_capable_) {
      throw CanError(fmt::format(
          "CAN interface {} does not carry CAN FD frames (its MTU is not {}); use classic CAN "
          "(--classic) or set the interface up for CAN FD",
          iface, CANFD_MTU));
    }
    const int on = 1;
    if (::setsockopt(socket_.get(), SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0) {
      throw CanError(
          fmt::format("CAN interface {}: cannot enable CAN FD frames: {}", iface, why(errno)));
    }
    fd_enabled_ = true;
  }
  if (!options.filters.empty()) {
    std::vector<can_filter> filters;
    filters.reserve(options.filters.size());
    for (const Filter& f : options.filters) {
      filters.push_back(can_filter{f.id, f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    if (::setsockopt(socket_.get(), SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      throw CanError(
          fmt::format("CAN interface {}: cannot set the receive filters: {}", iface, why(errno)));
    }
  }
  const can_err_mask_t mask = options.error_mask & CAN_ERR_MASK;
  if (::setsockopt(socket_.get(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) != 0) {
    throw CanError(
        fmt::format("CAN interface {}: cannot set the error frame mask: {}", iface, why(errno)));
  }
  if (options.receive_own) {
    const int on = 1;
    ::setsockopt(socket_.get(), SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof(on));
  }
  // SO_RXQ_OVFL: the kernel reports how many frames the socket's queue dropped
  const int on = 1;
  ::setsockopt(socket_.get(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on));

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(socket_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    throw CanError(fmt::format("cannot bind to CAN interface {}: {}", iface, why(errno)));
  }
}

IoStatus SocketCanTransport::send(const Frame& frame, double timeout) noexcept {
  if (frame.fd && !fd_enabled_) return IoStatus::kError;
  if (frame.len > (frame.fd ? kMaxFdPayload : kMaxClassicPayload)) return IoStatus::kError;
  canfd_frame raw{};
  raw.can_id = frame.id & CAN_SFF_MASK;
  raw.len = frame.len;
  if (frame.fd) raw.flags = static_cast<__u8>(CANFD_FDF | (frame.brs ? CANFD_BRS : 0));
  std::memcpy(raw.data, frame.data.data(), frame.len);
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
  for (;;) {
    const ssize_t n = ::write(socket_.get(), &raw, size);
    if (n == static_cast<ssize_t>(size)) return IoStatus::kOk;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) {
      // the interface's transmit queue is full: wait for room, once
      if (timeout <= 0) return IoStatus::kTimeout;
      short revents = 0;
      if (wait_fd(socket_.get(), POLLOUT, timeout, revents) <= 0) return IoStatus::kTimeout;
      timeout = 0;
      continue;
    }
    last_errno_ = n < 0 ? errno : EIO;
    return IoStatus::kError;
  }
}

IoStatus SocketCanTransport::receive(Frame& out, double timeout) noexcept {
  canfd_frame raw{};
  iovec iov{&raw, sizeof(raw)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t))];
  for (int attempt = 0; attempt < 2; ++attempt) {
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(socket_.get(), &msg, 0);
    if (n < 0) {
      if (errno == EINTR) {
        --attempt;
        continue;
      }
      if (errno != EAGAIN) {
        last_errno_ = errno;
        return IoStatus::kError;
      }
      if (attempt > 0 || timeout <= 0) return IoStatus::kTimeout;
      short revents = 0;
      const int r = wait_fd(socket_.get(), POLLIN, timeout, revents);
      if (r < 0 && errno != EINTR) {
        last_errno_ = errno;
        return IoStatus::kError;
      }
      if (r <= 0) return IoStatus::kTimeout;
      if (revents & (POLLERR | POLLHUP | POLLNVAL)) {
        last_errno_ = ENETDOWN;
        return IoStatus::kError;
      }
      continue;
    }
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        dropped_ = drops;
      }
    }
    Frame f;
    f.error = (raw.can_id & CAN_ERR_FLAG) != 0;
    f.id = f.error ? (raw.can_id & CAN_ERR_MASK)
                   : ((raw.can_id & CAN_EFF_FLAG) ? (raw.can_id & CAN_EFF_MASK) | 0x80000000u
                                                  : raw.can_id & CAN_SFF_MASK);
    f.fd = n == static_cast<ssize_t>(CANFD_MTU);
    f.brs = f.fd && (raw.flags & CANFD_BRS) != 0;
    f.len = static_cast<std::uint8_t>(raw.len > kMaxFdPayload ? kMaxFdPayload : raw.len);
    std::memcpy(f.data.data(), raw.data, f.len);
    out = f;
    return IoStatus::kOk;
  }
  return IoStatus::kTimeout;
}

}  // namespace graspctl::can
