#include "drivers/can_hand_backend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "drivers/socketcan.hpp"

namespace graspctl::can {

CanBackendConfig default_config(BusMode bus) noexcept {
  CanBackendConfig c;
  c.bus = bus;
  if (bus == BusMode::kClassic) {
    c.rate_hz = 200.0;
    c.state_timeout = 0.025;
  }
  return c;
}

CanHandBackend::CanHandBackend(const HandModel& model, Transport& transport, Clock& clock,
                               CanBackendConfig config)
    : model_(model),
      transport_(transport),
      clock_(clock),
      config_(config),
      period_(1.0 / config.rate_hz),
      fingers_(std::min(model.finger_count(), kMaxFingers)) {
  init();
}

CanHandBackend::CanHandBackend(const HandModel& model, std::unique_ptr<Transport> transport,
                               CanBackendConfig config)
    : model_(model),
      owned_transport_(std::move(transport)),
      owned_clock_(std::make_unique<SteadyClock>()),
      transport_(*owned_transport_),
      clock_(*owned_clock_),
      config_(config),
      period_(1.0 / config.rate_hz),
      fingers_(std::min(model.finger_count(), kMaxFingers)) {
  init();
}

void CanHandBackend::init() {
  if (!(config_.rate_hz > 0.0) || !(config_.state_timeout > 0.0) ||
      !(config_.connect_timeout > 0.0)) {
    throw CanError(fmt::format(
        "CAN backend: rate ({} Hz), state timeout ({} s) and connect timeout ({} s) must be "
        "positive",
        config_.rate_hz, config_.state_timeout, config_.connect_timeout));
  }
  if (config_.bus == BusMode::kClassic && config_.rate_hz > 350.0) {
    throw CanError(fmt::format(
        "CAN backend: classic CAN cannot carry a {}-finger hand at {} Hz (at most about 350 Hz "
        "at 1 Mbit/s; see docs/can-protocol.md); use CAN FD or a lower rate",
        fingers_, config_.rate_hz));
  }
  pending_.finger_count = fingers_;
  latest_.finger_count = fingers_;
  start_time_ = clock_.now();
}

CanHandBackend::~CanHandBackend() {
  stop();
}

void CanHandBackend::send(const Frame& frame) noexcept {
  if (transport_.send(frame, period_) == IoStatus::kOk) {
    ++counters_.frames_tx;
    counters_.bus_time += frame_time(frame, config_.timing);
  } else {
    ++counters_.send_failures;
  }
}

void CanHandBackend::send_control(ControlOp op) noexcept {
  Frame f;
  encode_control(ControlMsg{op, ++control_token_}, f);
  send(f);
}

void CanHandBackend::send_safe_command() noexcept {
  CommandMsg m;
  m.seq = ++command_seq_;
  m.enable = false;
  m.finger_count = fingers_;
  Frame f;
  if (config_.bus == BusMode::kFd) {
    encode_command(BusMode::kFd, m, f);
    send(f);
    return;
  }
  for (int i = 0; i < fingers_; ++i) {
    m.finger = i;
    encode_command(BusMode::kClassic, m, f);
    send(f);
  }
}

void CanHandBackend::latch(FaultCode code, const char* message) noexcept {
  if (fault_.code == FaultCode::kNone) {
    // the first fault is the cause; later ones are its consequences
    fault_.code = code;
    fault_.time = clock_.now();
    std::snprintf(fault_.message.data(), fault_.message.size(), "%s", message);
  }
  send_safe_command();
}

void CanHandBackend::on_state(const FingerStateMsg& msg) noexcept {
  if (msg.finger >= fingers_) {
    ++counters_.unexpected;
    return;
  }
  // unwrap the 32-bit (FD) or 16-bit (classic) counter into 64 bits
  const int bits = config_.bus == BusMode::kFd ? 32 : 16;
  const std::uint64_t modulus = std::uint64_t{1} << bits;
  std::uint64_t ext = msg.seq;
  if (have_raw_) {
    const std::uint64_t delta = (msg.seq + modulus - raw_last_) % modulus;
    const auto signed_delta =
        static_cast<std::int64_t>(delta >= modulus / 2 ? delta - modulus : delta);
    ext = static_cast<std::uint64_t>(static_cast<std::int64_t>(ext_last_) + signed_delta);
  }
  if (!have_raw_ || ext > ext_last_) {
    have_raw_ = true;
    raw_last_ = msg.seq;
    ext_last_ = ext;
  }
  if (have_latest_ && ext <= latest_seq_) return;  // a part of a state already complete
  if (!have_pending_ || ext > pending_seq_) {
    have_pending_ = true;
    pending_seq_ = ext;
    std::fill(std::begin(pending_parts_), std::end(pending_parts_), std::uint8_t{0});
  } else if (ext < pending_seq_) {
    return;  // an older state overtaken by a newer one: counted as lost when the newer completes
  }
  const int f = msg.finger;
  for (int j = 0; j < kDofPerFinger; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (msg.parts & kPartPosition) pending_.q(j, f) = msg.q[k];
    if (msg.parts & kPartVelocity) pending_.dq(j, f) = msg.dq[k];
    if (msg.parts & kPartTorque) pending_.tau(j, f) = msg.tau[k];
  }
  pending_parts_[f] = static_cast<std::uint8_t>(pending_parts_[f] | msg.parts);
  if (config_.bus == BusMode::kFd && msg.mode != hand_mode_) {
    hand_mode_ = msg.mode;
    if (running_ && msg.mode != HandMode::kEnabled) {
      latch(msg.mode == HandMode::kEstop ? FaultCode::kEmergencyStop : FaultCode::kHandFault,
            msg.mode == HandMode::kLimp ? "the hand went limp: its command watchdog fired"
                                        : "the hand left the enabled mode");
    }
  }
  for (int i = 0; i < fingers_; ++i) {
    if (pending_parts_[i] != kAllParts) return;
  }
  // complete: publish it
  if (have_latest_ && pending_seq_ > latest_seq_ + 1) {
    counters_.states_lost += pending_seq_ - latest_seq_ - 1;
  }
  latest_ = pending_;
  latest_.sequence = static_cast<std::uint32_t>(pending_seq_);
  latest_.time = static_cast<double>(pending_seq_) * period_;
  latest_.finger_count = fingers_;
  latest_seq_ = pending_seq_;
  have_latest_ = true;
  have_pending_ = false;
  last_state_time_ = clock_.now();
  ++counters_.states;
}

void CanHandBackend::process(const Frame& frame) noexcept {
  ++counters_.frames_rx;
  counters_.bus_time += frame_time(frame, config_.timing);
  switch (classify(frame)) {
    case MessageType::kStateFd:
    case MessageType::kStateClassic: {
      const bool fd_frame = classify(frame) == MessageType::kStateFd;
      if (fd_frame != (config_.bus == BusMode::kFd)) {
        ++counters_.unexpected;  // state frames of the other bus mode
        return;
      }
      FingerStateMsg m;
      if (decode_state(frame, m) != DecodeStatus::kOk) {
        ++counters_.malformed;
        return;
      }
      on_state(m);
      return;
    }
    case MessageType::kStatus: {
      StatusMsg s;
      if (decode_status(frame, s) != DecodeStatus::kOk) {
        ++counters_.malformed;
        return;
      }
      status_ = s;
      status_seen_ = true;
      const HandMode before = hand_mode_;
      hand_mode_ = s.mode;
      if (running_ && s.mode != HandMode::kEnabled && before != s.mode) {
        latch(s.mode == HandMode::kEstop ? FaultCode::kEmergencyStop : FaultCode::kHandFault,
              s.mode == HandMode::kLimp ? "the hand went limp: its command watchdog fired"
                                        : "the hand left the enabled mode");
      }
      return;
    }
    case MessageType::kHandFault: {
      HandFaultMsg h;
      if (decode_hand_fault(frame, h) != DecodeStatus::kOk) {
        ++counters_.malformed;
        return;
      }
      char text[128];
      std::snprintf(text, sizeof(text), "the hand reports a fault: %s (finger %d)",
                    to_string(h.fault), h.finger == 0xFF ? -1 : static_cast<int>(h.finger));
      latch(
          h.fault == HandFault::kEmergencyStop ? FaultCode::kEmergencyStop : FaultCode::kHandFault,
          text);
      return;
    }
    case MessageType::kEmergencyStop: {
      // honoured whatever its payload
      StopMsg s;
      if (decode_stop(frame, s) != DecodeStatus::kOk) ++counters_.malformed;
      latch(FaultCode::kEmergencyStop, s.source == StopSource::kHand
                                           ? "emergency stop from the hand"
                                           : "emergency stop from a host on the bus");
      return;
    }
    case MessageType::kBusError: {
      BusErrorInfo e;
      decode_bus_error(frame, e);
      ++counters_.error_frames;
      if (e.warning) ++counters_.error_warning;
      if (e.error_passive) ++counters_.error_passive;
      if (e.restarted) ++counters_.restarted;
      if (e.bus_off) {
        ++counters_.bus_off;
        latch(FaultCode::kBusError, "CAN bus-off: the controller stopped sending");
      }
      return;
    }
    case MessageType::kControl:
    case MessageType::kCommandFd:
    case MessageType::kCommandClassic:
    case MessageType::kUnknown:
      ++counters_.unexpected;
      return;
  }
}

int CanHandBackend::drain() noexcept {
  int n = 0;
  Frame f;
  // bounded, so that a flooded bus cannot hold a cycle forever
  for (; n < 4096; ++n) {
    const IoStatus s = transport_.receive(f, 0.0);
    if (s == IoStatus::kTimeout) break;
    if (s == IoStatus::kError) {
      latch(FaultCode::kBusError, "the CAN interface failed (down or gone)");
      break;
    }
    process(f);
  }
  counters_.rx_dropped = transport_.dropped();
  return n;
}

template <class Done>
bool CanHandBackend::wait_until(double deadline, Done done) noexcept {
  for (;;) {
    drain();
    if (done()) return true;
    const double now = clock_.now();
    if (now >= deadline) return false;
    Frame f;
    const IoStatus s = transport_.receive(f, deadline - now);
    if (s == IoStatus::kOk) {
      process(f);
    } else if (s == IoStatus::kError) {
      latch(FaultCode::kBusError, "the CAN interface failed (down or gone)");
      return done();
    }
  }
}

void CanHandBackend::start() {
  running_ = false;
  counters_ = CanCounters{};
  const std::uint64_t before = have_latest_ ? latest_seq_ : 0;
  const bool had = have_latest_;
  send_control(ControlOp::kEnable);
  const double deadline = clock_.now() + config_.connect_timeout;
  const bool ok = wait_until(deadline, [&] {
    return status_seen_ && hand_mode_ == HandMode::kEnabled && have_latest_ &&
           (!had || latest_seq_ > before);
  });
  if (!ok) {
    if (status_seen_ && status_.bus != config_.bus) {
      throw CanError(fmt::format("the hand speaks {} CAN, this host was set up for {}",
                                 status_.bus == BusMode::kFd ? "FD" : "classic",
                                 config_.bus == BusMode::kFd ? "FD" : "classic"));
    }
    if (status_seen_ && hand_mode_ != HandMode::kEnabled) {
      throw CanError(
          fmt::format("the hand did not enable: it is {} (clear it with 'graspctl hand enable')",
                      to_string(hand_mode_)));
    }
    throw CanError(fmt::format(
        "no answer from the hand within {:.0f} ms ({}); is it powered and "
        "on this bus, at {:.0f} Hz?",
        config_.connect_timeout * 1e3,
        status_seen_ ? "status seen, no complete state" : "no status", config_.rate_hz));
  }
  if (status_.rate_hz != 0 && std::abs(status_.rate_hz - config_.rate_hz) > 0.5) {
    throw CanError(fmt::format("the hand runs at {} Hz, this host was set up for {:.0f} Hz",
                               status_.rate_hz, config_.rate_hz));
  }
  fault_ = FaultReport{};
  running_ = true;
  read_seq_ = latest_seq_ - 1;  // the first state is fresh
  start_time_ = clock_.now();
}

BackendStatus CanHandBackend::read(HandState& out) noexcept {
  drain();
  out = latest_;
  read_seq_ = latest_seq_;
  read_time_ = clock_.now();
  awaiting_read_ = false;
  if (fault_.code != FaultCode::kNone) return BackendStatus::kFault;
  if (!running_) return BackendStatus::kStopped;
  return have_latest_ ? BackendStatus::kOk : BackendStatus::kTimeout;
}

BackendStatus CanHandBackend::write(const TorqueCommand& command) noexcept {
  if (fault_.code != FaultCode::kNone || !running_ || awaiting_read_) {
    send_safe_command();
    return fault_.code != FaultCode::kNone ? BackendStatus::kFault : BackendStatus::kStopped;
  }
  // late: the host took longer than a hand cycle from reading the state to answering it
  if (clock_.now() - read_time_ > period_) ++counters_.late_cycles;
  command_ = command;
  command_.finger_count = std::clamp(command.finger_count, 0, fingers_);
  counters_.clamped += static_cast<std::uint64_t>(clamp_to_limits(model_, command_));
  CommandMsg m;
  m.seq = ++command_seq_;
  m.enable = command_.enabled;
  m.finger_count = fingers_;
  put_torques(command_, command_.finger_count, m);
  Frame f;
  if (config_.bus == BusMode::kFd) {
    encode_command(BusMode::kFd, m, f);
    send(f);
  } else {
    CommandMsg one = m;
    one.finger_count = 1;
    for (int i = 0; i < fingers_; ++i) {
      one.finger = i;
      one.tau[0] = m.tau[static_cast<std::size_t>(i)];
      encode_command(BusMode::kClassic, one, f);
      send(f);
    }
  }
  ++counters_.commands;
  return BackendStatus::kOk;
}

BackendStatus CanHandBackend::wait_next_cycle() noexcept {
  if (!running_) return BackendStatus::kStopped;
  drain();
  if (fault_.code != FaultCode::kNone) {
    // keep the cycle's pace and keep the hand safe
    wait_until(clock_.now() + period_, [] { return false; });
    send_safe_command();
    return BackendStatus::kFault;
  }
  if (fresh()) return BackendStatus::kOk;
  const double deadline = last_state_time_ + config_.state_timeout;
  const bool ok =
      wait_until(deadline, [this] { return fresh() || fault_.code != FaultCode::kNone; });
  if (fault_.code != FaultCode::kNone) return BackendStatus::kFault;
  if (!ok) {
    ++counters_.watchdog_trips;
    char text[128];
    std::snprintf(text, sizeof(text),
                  "no fresh hand state for %.1f ms (watchdog deadline %.1f ms): torque zeroed",
                  (clock_.now() - last_state_time_) * 1e3, config_.state_timeout * 1e3);
    latch(FaultCode::kStaleState, text);
    return BackendStatus::kTimeout;
  }
  return BackendStatus::kOk;
}

BackendStatus CanHandBackend::emergency_stop() noexcept {
  Frame f;
  encode_stop(StopMsg{StopSource::kHost, StopReason::kOperator, ++command_seq_}, f);
  send(f);
  latch(FaultCode::kEmergencyStop, "emergency stop requested by the operator");
  return BackendStatus::kStopped;
}

BackendStatus CanHandBackend::stop() noexcept {
  send_safe_command();
  send_control(ControlOp::kDisable);
  running_ = false;
  return BackendStatus::kStopped;
}

BackendStatus CanHandBackend::recover() noexcept {
  if (fault_.code == FaultCode::kNone && running_) return BackendStatus::kOk;
  const std::uint64_t before = latest_seq_;
  const bool had = have_latest_;
  send_control(ControlOp::kClear);
  send_control(ControlOp::kEnable);
  running_ = false;
  const FaultReport old = fault_;
  fault_ = FaultReport{};
  // keep commanding zero torque while waiting: a lockstep hand steps only on commands
  const double deadline = clock_.now() + config_.connect_timeout;
  const auto back = [&] {
    return hand_mode_ == HandMode::kEnabled && have_latest_ && (!had || latest_seq_ > before);
  };
  bool ok = false;
  while (!ok && clock_.now() < deadline) {
    ok = wait_until(std::min(deadline, clock_.now() + config_.state_timeout), back);
    if (!ok) send_safe_command();
  }
  if (!ok || fault_.code != FaultCode::kNone) {
    if (fault_.code == FaultCode::kNone) fault_ = old;
    send_safe_command();
    return BackendStatus::kFault;
  }
  running_ = true;
  awaiting_read_ = true;  // motion resumes only from the state read() returns next
  return BackendStatus::kOk;
}

double CanHandBackend::bus_load() const noexcept {
  const double elapsed = clock_.now() - start_time_;
  return elapsed > 0 ? counters_.bus_time / elapsed : 0.0;
}

std::unique_ptr<CanHandBackend> open_can_backend(const std::string& spec, const HandModel& model,
                                                 CanBackendConfig config) {
  std::string iface = spec;
  if (iface.rfind("can:", 0) == 0) iface = iface.substr(4);
  SocketCanOptions options;
  options.fd = config.bus == BusMode::kFd;
  // only what the hand sends: stops, faults, states, status
  options.filters = {{id::kEmergencyStop, 0x7FF},
                     {id::kHandFault, 0x7FF},
                     {id::kStateFd, 0x700},
                     {id::kStateClassic, 0x700},
                     {id::kStatus, 0x7FF}};
  auto transport = std::make_unique<SocketCanTransport>(iface, options);
  return std::make_unique<CanHandBackend>(model, std::move(transport), config);
}

}  // namespace graspctl::can
