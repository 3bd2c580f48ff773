#include "drivers/hand_emulator.hpp"

#include <algorithm>
#include <cstdio>

namespace graspctl::can {

HandEmulator::HandEmulator(HandBackend& hand, Transport& transport, Clock& clock,
                           EmulatorConfig config, Log log)
    : hand_(hand),
      transport_(transport),
      clock_(clock),
      config_(config),
      log_(std::move(log)),
      period_(1.0 / config.rate_hz),
      fingers_(std::min(hand.model().finger_count(), kMaxFingers)) {
  command_.finger_count = fingers_;
  command_.enabled = false;
  classic_.finger_count = fingers_;
  hand_.read(state_);
  next_status_ = clock_.now();
}

void HandEmulator::say(const char* line) noexcept {
  if (log_) log_(line);
}

void HandEmulator::send(const Frame& frame) noexcept {
  if (transport_.send(frame, period_) == IoStatus::kOk) ++counters_.frames_tx;
}

void HandEmulator::send_status() noexcept {
  StatusMsg s;
  s.mode = mode_;
  s.last_fault = last_fault_;
  s.bus = config_.bus;
  s.command_timeout_ms =
      static_cast<std::uint16_t>(std::clamp(config_.command_timeout * 1e3 + 0.5, 0.0, 65535.0));
  s.rate_hz = static_cast<std::uint16_t>(std::clamp(config_.rate_hz + 0.5, 0.0, 65535.0));
  Frame f;
  encode_status(s, f);
  send(f);
  next_status_ = clock_.now() + config_.status_period;
}

void HandEmulator::send_state() noexcept {
  Frame frames[3];
  for (int i = 0; i < fingers_; ++i) {
    FingerStateMsg m;
    m.seq = seq_;
    m.mode = mode_;
    m.finger = i;
    for (int j = 0; j < kDofPerFinger; ++j) {
      const auto k = static_cast<std::size_t>(j);
      m.q[k] = state_.q(j, i);
      m.dq[k] = state_.dq(j, i);
      m.tau[k] = state_.tau(j, i);
    }
    const int n = encode_state(config_.bus, m, frames);
    for (int k = 0; k < n; ++k)
      send(frames[k]);
  }
}

void HandEmulator::limp_motors() noexcept {
  command_.tau.setZero();
  command_.enabled = false;
  have_command_ = false;
}

void HandEmulator::set_mode(HandMode mode, HandFault fault, const char* why) noexcept {
  const HandMode before = mode_;
  mode_ = mode;
  if (fault != HandFault::kNone) {
    last_fault_ = fault;
    HandFaultMsg h;
    h.fault = fault;
    h.seq = seq_;
    Frame f;
    encode_hand_fault(h, f);
    send(f);
  }
  if (mode != HandMode::kEnabled) limp_motors();
  send_status();
  if (before != mode) {
    char line[200];
    std::snprintf(line, sizeof(line), "hand-emulator: %s -> %s: %s", to_string(before),
                  to_string(mode), why);
    say(line);
  }
}

void HandEmulator::on_command(const CommandMsg& msg) noexcept {
  if (msg.seq == last_command_seq_ && have_command_) return;  // a repeat is not fresh
  if (counters_.commands > 0) {
    const std::uint32_t modulus = config_.bus == BusMode::kFd ? 0 : 256;
    std::uint32_t gap = msg.seq - last_command_seq_;
    if (modulus != 0) gap %= modulus;
    if (gap > 1 && gap < 0x80000000u) counters_.commands_lost += gap - 1;
  }
  last_command_seq_ = msg.seq;
  last_command_time_ = clock_.now();
  ++counters_.commands;
  fresh_ = true;
  if (mode_ != HandMode::kEnabled) return;  // commands move nothing unless enabled
  command_.tau.setZero();
  command_.finger_count = fingers_;
  command_.sequence = msg.seq;
  command_.enabled = msg.enable;
  take_torques(msg, std::min(msg.finger_count, fingers_), command_);
  // the hand enforces its limits too, whatever the host did
  clamp_to_limits(hand_.model(), command_);
  have_command_ = true;
}

void HandEmulator::process(const Frame& frame) noexcept {
  ++counters_.frames_rx;
  switch (classify(frame)) {
    case MessageType::kEmergencyStop: {
      ++counters_.stops;
      set_mode(HandMode::kEstop, HandFault::kEmergencyStop, "emergency stop: motors off");
      return;
    }
    case MessageType::kControl: {
      ControlMsg c;
      if (decode_control(frame, c) != DecodeStatus::kOk) {
        ++counters_.malformed;
        return;
      }
      if (c.op == ControlOp::kDisable) {
        set_mode(HandMode::kDisabled, HandFault::kNone, "disabled by the host");
      } else if (c.op == ControlOp::kClear) {
        if (mode_ != HandMode::kEnabled) {
          last_fault_ = HandFault::kNone;
          set_mode(HandMode::kDisabled, HandFault::kNone, "cleared by the host");
        } else {
          send_status();
        }
      } else if (mode_ == HandMode::kEstop || mode_ == HandMode::kFault) {
        send_status();  // enabling needs a clear first
      } else {
        last_command_time_ = clock_.now();
        have_command_ = false;
        set_mode(HandMode::kEnabled, HandFault::kNone, "enabled by the host");
        state_requested_ = true;
      }
      return;
    }
    case MessageType::kCommandFd: {
      if (config_.bus != BusMode::kFd) {
        ++counters_.unexpected;
        return;
      }
      CommandMsg m;
      if (decode_command(frame, m) != DecodeStatus::kOk || m.finger_count > fingers_) {
        ++counters_.malformed;
        return;
      }
      on_command(m);
      return;
    }
    case MessageType::kCommandClassic: {
      if (config_.bus != BusMode::kClassic) {
        ++counters_.unexpected;
        return;
      }
      CommandMsg m;
      if (decode_command(frame, m) != DecodeStatus::kOk || m.finger >= fingers_) {
        ++counters_.malformed;
        return;
      }
      const auto seq = static_cast<std::uint8_t>(m.seq);
      if (classic_mask_ == 0 || seq != classic_seq_) {
        classic_seq_ = seq;
        classic_mask_ = 0;
        classic_enable_ = true;
        classic_.tau.setZero();
      }
      classic_mask_ = static_cast<std::uint8_t>(classic_mask_ | (1u << m.finger));
      classic_enable_ = classic_enable_ && m.enable;
      for (int j = 0; j < kDofPerFinger; ++j) {
        classic_.tau(j, m.finger) = m.tau[0][static_cast<std::size_t>(j)];
      }
      if (classic_mask_ == (1u << fingers_) - 1u) {
        CommandMsg whole;
        whole.seq = seq;
        whole.enable = classic_enable_;
        whole.finger_count = fingers_;
        put_torques(classic_, fingers_, whole);
        classic_mask_ = 0;
        on_command(whole);
      }
      return;
    }
    default:
      ++counters_.unexpected;  // states and status of another hand, unknown identifiers
      return;
  }
}

bool HandEmulator::check_watchdog() noexcept {
  if (mode_ != HandMode::kEnabled) return false;
  const double silent = clock_.now() - last_command_time_;
  if (silent <= config_.command_timeout) return false;
  ++counters_.watchdog_trips;
  char why[160];
  std::snprintf(why, sizeof(why), "no fresh command for %.1f ms (deadline %.1f ms): motors limp",
                silent * 1e3, config_.command_timeout * 1e3);
  set_mode(HandMode::kLimp, HandFault::kCommandWatchdog, why);
  return true;
}

void HandEmulator::poll() noexcept {
  Frame f;
  for (int n = 0; n < 4096 && transport_.receive(f, 0.0) == IoStatus::kOk; ++n)
    process(f);
  check_watchdog();
  if (clock_.now() >= next_status_) send_status();
}

void HandEmulator::cycle() noexcept {
  check_watchdog();
  TorqueCommand applied = command_;
  if (mode_ != HandMode::kEnabled || !have_command_) {
    applied.tau.setZero();
    applied.enabled = false;
  }
  applied.sequence = seq_ + 1;
  hand_.write(applied);
  const BackendStatus stepped = hand_.wait_next_cycle();
  const BackendStatus got = hand_.read(state_);
  ++seq_;
  ++counters_.cycles;
  fresh_ = false;
  if ((stepped != BackendStatus::kOk || got != BackendStatus::kOk || !all_finite(state_)) &&
      mode_ != HandMode::kFault) {
    ++counters_.hand_faults;
    // what the fault was, if it is the one that ends the enabled mode (not a consequence of a
    // limp or stopped hand), before the frames that report it go out
    if (mode_ == HandMode::kEnabled && served_fault_.load() == FaultCode::kNone) {
      const FaultCode code = hand_.fault().code;
      served_fault_.store(code == FaultCode::kNone ? FaultCode::kHandFault : code,
                          std::memory_order_release);
    }
    set_mode(HandMode::kFault, HandFault::kSensor, hand_.fault().message.data());
  }
  send_state();
}

void HandEmulator::run(const std::atomic<bool>& stop) noexcept {
  send_status();
  send_state();
  double next = clock_.now() + period_;
  while (!stop.load(std::memory_order_relaxed)) {
    if (config_.lockstep) {
      // one cycle per fresh command; the wait is bounded so that the watchdog and the heartbeat
      // stay alive, and no shorter, so that a host slower than the rate is not polled for nothing
      Frame f;
      const IoStatus s =
          transport_.receive(f, std::min(config_.status_period, config_.command_timeout / 4));
      if (s == IoStatus::kOk) process(f);
      poll();
      if (state_requested_) {
        state_requested_ = false;
        send_state();
      }
      if (fresh_) cycle();
      continue;
    }
    // free-running: a cycle every period, frames handled in between
    for (;;) {
      const double now = clock_.now();
      if (now >= next) break;
      Frame f;
      if (transport_.receive(f, next - now) == IoStatus::kOk) process(f);
    }
    poll();
    state_requested_ = false;
    cycle();
    next += period_;
    if (clock_.now() > next + 10 * period_) next = clock_.now() + period_;  // fell far behind
  }
  // silent from here, as a hand that lost power: the host's watchdog notices
  limp_motors();
  TorqueCommand off = command_;
  off.enabled = false;
  hand_.write(off);
  mode_ = HandMode::kDisabled;
}

}  // namespace graspctl::can
