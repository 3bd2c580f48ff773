#include "trials/can_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <utility>

#include "controller/errors.hpp"
#include "drivers/socketcan.hpp"

namespace graspctl {
namespace {

// the link's cycle rate: the simulated hand's own, since the emulator steps it once a cycle [Hz]
double link_rate(const HandBackend& simulated, double asked) {
  const double native = 1.0 / simulated.cycle_period();
  if (asked == 0.0) return native;
  if (!(asked > 0.0) || std::abs(asked - native) > 1e-9 * native) {
    throw ConfigError(fmt::format(
        "CAN link: the rate {} Hz is not the simulated hand's {} Hz (one hand cycle is one "
        "simulated cycle; set the controller's cycle_period instead)",
        asked, native));
  }
  return native;
}

// a link's fault message for a simulated hand that blew up
constexpr const char* kBlowUpOverCan =
    "the simulated hand blew up (NaN, a runaway body or a torn joint); over CAN: a sensor fault";

// the CAN path in process: the frames are encoded and decoded as the driver and the emulator do,
// and the simulated hand steps once per command, as the lockstep emulator steps it
class WireLink final : public HandBackend {
 public:
  WireLink(HandBackend& simulated, can::BusMode bus)
      : hand_(simulated),
        bus_(bus),
        period_(1.0 / link_rate(simulated, 0.0)),
        fingers_(std::min(simulated.model().finger_count(), kMaxFingers)) {
    if (bus == can::BusMode::kClassic && 1.0 / period_ > 350.0) {
      throw can::CanError(fmt::format(
          "CAN link: classic CAN cannot carry a {}-finger hand at {} Hz (at most about 350 Hz "
          "at 1 Mbit/s; see docs/can-protocol.md); use CAN FD or a lower rate",
          fingers_, 1.0 / period_));
    }
    latest_.finger_count = fingers_;
    hand_.read(raw_);
    publish();
  }

  const HandModel& model() const noexcept override { return hand_.model(); }
  double cycle_period() const noexcept override { return period_; }
  BackendStatus read(HandState& out) noexcept override {
    out = latest_;
    return fault_.code == FaultCode::kNone ? BackendStatus::kOk : BackendStatus::kFault;
  }
  BackendStatus write(const TorqueCommand& command) noexcept override {
    if (fault_.code != FaultCode::kNone) return BackendStatus::kFault;
    // the driver's side: clamp, then the command frames
    TorqueCommand host = command;
    host.finger_count = std::clamp(command.finger_count, 0, fingers_);
    clamp_to_limits(hand_.model(), host);
    can::CommandMsg m;
    m.seq = ++command_seq_;
    m.enable = host.enabled;
    m.finger_count = fingers_;
    can::put_torques(host, host.finger_count, m);
    can::CommandMsg got;
    can::Frame f;
    if (bus_ == can::BusMode::kFd) {
      can::encode_command(can::BusMode::kFd, m, f);
      can::decode_command(f, got);
    } else {
      // one frame per finger; the hand applies the command once all of them arrived
      got.seq = m.seq;
      got.enable = true;
      got.finger_count = fingers_;
      for (int i = 0; i < fingers_; ++i) {
        can::CommandMsg one = m;
        one.finger_count = 1;
        one.finger = i;
        one.tau[0] = m.tau[static_cast<std::size_t>(i)];
        can::encode_command(can::BusMode::kClassic, one, f);
        can::CommandMsg part;
        can::decode_command(f, part);
        got.enable = got.enable && part.enable;
        got.tau[static_cast<std::size_t>(i)] = part.tau[0];
      }
    }
    // the hand's side: its own clamp, whatever the host did
    applied_.tau.setZero();
    applied_.finger_count = fingers_;
    applied_.enabled = got.enable;
    can::take_torques(got, std::min(got.finger_count, fingers_), applied_);
    clamp_to_limits(hand_.model(), applied_);
    fresh_ = true;
    return BackendStatus::kOk;
  }
  BackendStatus wait_next_cycle() noexcept override {
    if (fault_.code != FaultCode::kNone) return BackendStatus::kFault;
    if (!fresh_) {
      set_fault(FaultCode::kStaleState, "no command this cycle: the lockstep hand did not step");
      return BackendStatus::kTimeout;
    }
    fresh_ = false;
    applied_.sequence = static_cast<std::uint32_t>(seq_ + 1);
    hand_.write(applied_);
    const BackendStatus stepped = hand_.wait_next_cycle();
    const BackendStatus got = hand_.read(raw_);
    ++seq_;
    if (stepped != BackendStatus::kOk || got != BackendStatus::kOk || !all_finite(raw_)) {
      // as CanLink::fault() reports it: a blow-up by its name, any other fault as the hand's
      if (hand_.fault().code == FaultCode::kNumerical)
        set_fault(FaultCode::kNumerical, kBlowUpOverCan);
      else
        set_fault(FaultCode::kHandFault, "the hand reports a fault: sensor (finger -1)");
      return BackendStatus::kFault;
    }
    publish();
    return BackendStatus::kOk;
  }
  FaultReport fault() const noexcept override { return fault_; }

 private:
  void set_fault(FaultCode code, const char* message) noexcept {
    fault_.code = code;
    fault_.time = static_cast<double>(seq_) * period_;
    std::snprintf(fault_.message.data(), fault_.message.size(), "%s", message);
  }
  // the emulator's state frames, decoded as the driver decodes them
  void publish() noexcept {
    can::Frame frames[3];
    for (int i = 0; i < fingers_; ++i) {
      can::FingerStateMsg m;
      m.seq = static_cast<std::uint32_t>(seq_);
      m.mode = can::HandMode::kEnabled;
      m.finger = i;
      for (int j = 0; j < kDofPerFinger; ++j) {
        const auto k = static_cast<std::size_t>(j);
        m.q[k] = raw_.q(j, i);
        m.dq[k] = raw_.dq(j, i);
        m.tau[k] = raw_.tau(j, i);
      }
      const int n = can::encode_state(bus_, m, frames);
      for (int k = 0; k < n; ++k) {
        can::FingerStateMsg d;
        if (can::decode_state(frames[k], d) != can::DecodeStatus::kOk) continue;
        for (int j = 0; j < kDofPerFinger; ++j) {
          const auto s = static_cast<std::size_t>(j);
          if (d.parts & can::kPartPosition) latest_.q(j, i) = d.q[s];
          if (d.parts & can::kPartVelocity) latest_.dq(j, i) = d.dq[s];
          if (d.parts & can::kPartTorque) latest_.tau(j, i) = d.tau[s];
        }
      }
    }
    latest_.sequence = static_cast<std::uint32_t>(seq_);
    latest_.time = static_cast<double>(seq_) * period_;
    latest_.finger_count = fingers_;
  }

  HandBackend& hand_;
  can::BusMode bus_;
  double period_;
  int fingers_;
  std::uint64_t seq_ = 0;  // the hand's cycle counter
  std::uint32_t command_seq_ = 0;
  HandState raw_;     // what the simulated hand measured
  HandState latest_;  // what the driver decoded from it
  TorqueCommand applied_;
  bool fresh_ = false;
  FaultReport fault_;
};

}  // namespace

CanLink::CanLink(HandBackend& simulated, const CanLinkConfig& config) : config_(config) {
  config_.rate_hz = link_rate(simulated, config.rate_hz);
  if (!(config_.command_timeout > 0.0)) {
    throw ConfigError(
        fmt::format("CAN link: the emulator's command timeout ({} s) must be positive",
                    config_.command_timeout));
  }
  can::CanBackendConfig bc = can::default_config(config_.bus);
  bc.rate_hz = config_.rate_hz;
  bc.state_timeout = config_.state_timeout;
  bc.connect_timeout = config_.connect_timeout;

  // the driver first: a configuration it refuses throws before any thread runs
  if (config_.iface.empty()) {
    bus_ = std::make_unique<can::VirtualBus>(clock_);
    hand_side_ = bus_->connect();
    driver_ = std::make_unique<can::CanHandBackend>(simulated.model(), bus_->connect(), bc);
  } else {
    can::SocketCanOptions options;
    options.fd = config_.bus == can::BusMode::kFd;
    hand_side_ = std::make_unique<can::SocketCanTransport>(config_.iface, options);
    driver_ = can::open_can_backend(config_.iface, simulated.model(), bc);
  }

  can::EmulatorConfig ec;
  ec.bus = config_.bus;
  ec.rate_hz = config_.rate_hz;
  ec.command_timeout = config_.command_timeout;
  ec.lockstep = true;
  emulator_ = std::make_unique<can::HandEmulator>(simulated, *hand_side_, clock_, ec, config_.log);
  // the simulated hand sets up whatever its thread needs itself (SimBackend: ODE's data)
  thread_ = std::thread([this] { emulator_->run(stop_); });
  try {
    driver_->start();
  } catch (...) {
    stop_emulator();
    throw;
  }
}

FaultReport CanLink::fault() const noexcept {
  FaultReport f = driver_->fault();
  if (f.code == FaultCode::kHandFault && emulator_->served_fault() == FaultCode::kNumerical) {
    f.code = FaultCode::kNumerical;
    std::snprintf(f.message.data(), f.message.size(), "%s", kBlowUpOverCan);
  }
  return f;
}

CanLink::~CanLink() {
  // the emulator first, so that the world does not step after the trial has judged it
  stop_emulator();
  driver_->stop();
}

void CanLink::stop_emulator() noexcept {
  stop_.store(true);
  if (!thread_.joinable()) return;
  try {
    thread_.join();
  } catch (const std::exception&) {
    // join fails only for a thread that cannot be joined, which joinable() excluded
  }
}

HandLink can_link(CanLinkConfig config) {
  return [config = std::move(config)](HandBackend& simulated) -> std::unique_ptr<HandBackend> {
    return std::make_unique<CanLink>(simulated, config);
  };
}

HandLink wire_link(can::BusMode bus) {
  return [bus](HandBackend& simulated) -> std::unique_ptr<HandBackend> {
    return std::make_unique<WireLink>(simulated, bus);
  };
}

}  // namespace graspctl
