#include "tests/drivers/fault_bench.hpp"
#include "protocol/data_files.hpp"

#include <linux/can/error.h>

#include <algorithm>
#include <cmath>

namespace graspctl::can::test {
namespace {

constexpr std::size_t kQueue = 1 << 14;
constexpr std::int64_t kHeartbeatNs = 100'000'000;

// the host's end of the bus, as the backend sees it: every call goes through the bench
class BenchTransport final : public Transport {
 public:
  explicit BenchTransport(FaultBench& bench) : bench_(bench) {}
  IoStatus send(const Frame& frame, double timeout) noexcept override {
    return bench_.host_send(frame, timeout);
  }
  IoStatus receive(Frame& out, double timeout) noexcept override {
    return bench_.host_receive(out, timeout);
  }
  std::uint64_t dropped() const noexcept override { return bench_.host_dropped(); }

 private:
  FaultBench& bench_;
};

bool passes(const std::vector<Filter>& filters, const Frame& f) {
  return f.error || std::any_of(filters.begin(), filters.end(), [&](const Filter& x) {
           return (f.id & x.mask) == (x.id & x.mask);
         });
}

// bus time of one cycle's own frames (the hand's state, the host's command) over the period
double legit_share(BusMode bus, double period, const BitTiming& timing) {
  Frame states[3];
  const int parts = encode_state(bus, FingerStateMsg{}, states);
  Frame command;
  encode_command(bus, CommandMsg{}, command);
  const int fingers = 5;
  const double per_cycle = fingers * parts * frame_time(states[0], timing) +
                           (bus == BusMode::kFd ? 1 : fingers) * frame_time(command, timing);
  return per_cycle / period;
}

}  // namespace

// the hand's end of the bus: remembers the frames of the last state and the last heartbeat
class HandSide final : public Transport {
 public:
  HandSide(FaultBench& bench, VirtualEndpoint& end) : bench_(bench), end_(end) {}
  IoStatus send(const Frame& frame, double timeout) noexcept override {
    const MessageType type = classify(frame);
    if (type == MessageType::kStateFd || type == MessageType::kStateClassic) {
      bench_.last_states_.push_back(frame);
    } else if (type == MessageType::kStatus) {
      bench_.last_status_ = frame;
    }
    return end_.send(frame, timeout);
  }
  IoStatus receive(Frame& out, double timeout) noexcept override {
    return end_.receive(out, timeout);
  }

 private:
  FaultBench& bench_;
  VirtualEndpoint& end_;
};

const char* to_string(Fault fault) noexcept {
  switch (fault) {
    case Fault::kSilence:
      return "silence";
    case Fault::kFrozen:
      return "frozen";
    case Fault::kBusOff:
      return "bus-off";
  }
  return "?";
}

std::vector<Filter> host_filters() {
  return {{id::kEmergencyStop, 0x7FF},
          {id::kHandFault, 0x7FF},
          {id::kStateFd, 0x700},
          {id::kStateClassic, 0x700},
          {id::kStatus, 0x7FF}};
}

Frame garbage_frame(std::mt19937_64& rng, BusMode bus) {
  Frame f;
  f.fd = bus == BusMode::kFd && rng() % 2 == 0;
  f.brs = f.fd;
  // a known identifier with a wrong length, an unknown one, or an extended one
  static constexpr std::uint32_t kKnown[] = {id::kHandFault, id::kControl, id::kCommandFd,
                                             0x111,          id::kStateFd, 0x204,
                                             0x301,          0x312,        id::kStatus};
  const int kind = static_cast<int>(rng() % 3);
  const std::uint32_t known = kKnown[rng() % std::size(kKnown)];
  const auto len = [&](int max) { return static_cast<std::uint8_t>(rng() % (max + 1)); };
  f.len = f.fd ? static_cast<std::uint8_t>(fd_length_for(len(64))) : len(8);
  if (kind == 0) {
    f.id = known;
    // the lengths the protocol uses: 8 (classic, control, status, fault), 24 (FD state), 48
    while (f.len == 8 || f.len == 24 || f.len == 48)
      f.len = f.fd ? static_cast<std::uint8_t>(fd_length_for(len(64))) : len(7);
  } else if (kind == 1) {
    do {
      f.id = static_cast<std::uint32_t>(rng() % 0x800);
    } while (f.id == id::kEmergencyStop || classify(f) != MessageType::kUnknown);
  } else {
    f.id = 0x80000000u | static_cast<std::uint32_t>(rng() % 0x20000000u);
  }
  for (int i = 0; i < f.len; ++i)
    f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(rng());
  return f;
}

FaultBench::FaultBench(std::uint64_t seed, BusMode bus, bool flood)
    : bus_mode_(bus),
      config_(default_config(bus)),
      period_ns_(std::llround(1e9 / config_.rate_hz)),
      rng_(seed),
      flood_(flood),
      legit_share_(legit_share(bus, 1.0 / config_.rate_hz, config_.timing)),
      bus_(clock_, kQueue),
      host_end_(bus_.connect(host_filters())),
      hand_end_(bus_.connect({}, false)),
      garbage_end_(bus_.connect({}, false)),
      monitor_(bus_.connect({}, false)),
      hand_(default_hand_model(), 1.0 / config_.rate_hz) {
  host_transport_ = std::make_unique<BenchTransport>(*this);
  hand_transport_ = std::make_unique<HandSide>(*this, *hand_end_);
  EmulatorConfig ec;
  ec.bus = bus;
  ec.rate_hz = config_.rate_hz;
  ec.command_timeout = bus == BusMode::kFd ? 0.020 : 0.050;  // graspctl hand-emulator's
  emulator_ = std::make_unique<HandEmulator>(hand_, *hand_transport_, clock_, ec);
  host_ = std::make_unique<CanHandBackend>(default_hand_model(), *host_transport_, clock_, config_);
  next_garbage_ = flood_ ? 0 : kNever;
}

FaultBench::~FaultBench() {
  host_.reset();
  emulator_.reset();
}

std::int64_t FaultBench::now_ns() const {
  return std::llround(clock_.now() * 1e9);
}

void FaultBench::fault_at(Fault fault, std::int64_t t_ns) {
  fault_ = fault;
  next_fault_ = t_ns;
}

std::int64_t FaultBench::next_event() const {
  return std::min({next_cycle_, next_garbage_, next_fault_});
}

void FaultBench::run_next_event() {
  const std::int64_t t = next_event();
  if (t > now_ns()) clock_.advance(static_cast<double>(t - now_ns()) * 1e-9);
  if (t == next_fault_) {
    next_fault_ = kNever;
    begin_fault();
  } else if (t == next_cycle_) {
    next_cycle_ += period_ns_;
    hand_cycle();
  } else {
    send_garbage();
  }
}

void FaultBench::run_until(std::int64_t t_ns) {
  while (next_event() <= t_ns)
    run_next_event();
  if (t_ns > now_ns()) clock_.advance(static_cast<double>(t_ns - now_ns()) * 1e-9);
}

void FaultBench::hand_cycle() {
  const std::int64_t now = now_ns();
  if (in_fault_ && fault_ == Fault::kSilence) return;
  if (in_fault_ && fault_ == Fault::kFrozen) {
    for (const Frame& f : last_states_)
      hand_end_->send(f);
    if (now >= next_heartbeat_) {
      hand_end_->send(last_status_);
      next_heartbeat_ += kHeartbeatNs;
    }
    return;
  }
  const HandMode before = emulator_->mode();
  const std::uint64_t commands = emulator_->counters().commands;
  emulator_->poll();
  if (emulator_->counters().commands > commands) last_command_seen_ = now;
  last_states_.clear();
  emulator_->cycle();
  last_state_ = now;
  if (before == HandMode::kEnabled && emulator_->mode() == HandMode::kLimp &&
      went_limp_ == kNever) {
    went_limp_ = now;
    last_command_before_limp_ = last_command_seen_;
  }
  drain_monitor();
}

void FaultBench::send_garbage() {
  const Frame f = garbage_frame(rng_, bus_mode_);
  garbage_end_->send(f);
  ++garbage_sent_;
  if (passes(host_filters(), f)) ++garbage_to_host_;
  // the next one when this one and its share of the cycle's own frames have left the bus
  const double gap = frame_time(f, config_.timing) / std::max(1.0 - legit_share_, 0.05);
  next_garbage_ += std::max<std::int64_t>(1, std::llround(gap * 1e9));
}

void FaultBench::begin_fault() {
  in_fault_ = true;
  fault_began_ = now_ns();
  last_state_before_fault_ = last_state_;
  next_heartbeat_ = now_ns();
  load_at_fault_ = bus_load();
  if (fault_ == Fault::kBusOff) {
    Frame e;
    e.error = true;
    e.len = 8;
    e.id = CAN_ERR_BUSOFF;
    bus_.inject(e);
  }
}

void FaultBench::end_fault() {
  if (in_fault_ && fault_ == Fault::kBusOff) {
    Frame e;
    e.error = true;
    e.len = 8;
    e.id = CAN_ERR_RESTARTED;
    bus_.inject(e);
  }
  in_fault_ = false;
}

void FaultBench::drain_monitor() {
  Frame f;
  while (monitor_->receive(f, 0.0) == IoStatus::kOk)
    bus_time_ += frame_time(f, config_.timing);
}

double FaultBench::bus_load() {
  drain_monitor();
  const double elapsed = static_cast<double>(now_ns()) * 1e-9;
  return elapsed > 0 ? bus_time_ / elapsed : 0.0;
}

IoStatus FaultBench::host_send(const Frame& frame, double timeout) noexcept {
  if (host_silent_) return IoStatus::kOk;  // its process is gone: nothing reaches the bus
  CommandMsg m;
  if (decode_command(frame, m) == DecodeStatus::kOk) {
    bool zero = !m.enable;
    for (const auto& finger : m.tau) {
      for (double t : finger)
        zero = zero && t == 0.0;
    }
    sent_.push_back({now_ns(), m, zero});
  }
  return host_end_->send(frame, timeout);
}

IoStatus FaultBench::host_receive(Frame& out, double timeout) noexcept {
  // rounded up, as ManualClock rounds a sleep: a wait for any time after now moves the clock
  const std::int64_t deadline =
      now_ns() + std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(timeout * 1e9)));
  for (;;) {
    while (next_event() <= now_ns())
      run_next_event();
    const IoStatus s = host_end_->receive(out, 0.0);
    if (s != IoStatus::kTimeout) return s;
    if (next_event() > deadline) {
      if (deadline > now_ns()) clock_.advance(static_cast<double>(deadline - now_ns()) * 1e-9);
      return IoStatus::kTimeout;
    }
    run_next_event();
  }
}

}  // namespace graspctl::can::test
