// graspctl hand status|enable|disable|estop --iface IFACE: the real hand (or the hand emulator)
// over SocketCAN, as docs/can-protocol.md describes it.
#include <fmt/format.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <ostream>
#include <string>
#include <thread>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "drivers/can_protocol.hpp"
#include "drivers/clock.hpp"
#include "drivers/hand_emulator.hpp"
#include "drivers/socketcan.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "sim/held_hand.hpp"
#include "sim/sim_backend.hpp"

namespace graspctl {
namespace {

struct HandOptions {
  std::string iface;
  bool classic = false;
  int timeout_ms = 500;
};

// what was heard on the bus while listening
struct Heard {
  std::optional<can::StatusMsg> status;
  std::array<std::optional<can::FingerStateMsg>, kMaxFingers> fingers;
  int error_frames = 0;
  int error_passive = 0;
  int bus_off = 0;
  int frames = 0;
};

void note(Heard& heard, const can::Frame& f) {
  ++heard.frames;
  switch (can::classify(f)) {
    case can::MessageType::kStatus: {
      can::StatusMsg s;
      if (can::decode_status(f, s) == can::DecodeStatus::kOk) heard.status = s;
      return;
    }
    case can::MessageType::kStateFd:
    case can::MessageType::kStateClassic: {
      const int finger = can::classify(f) == can::MessageType::kStateFd
                             ? static_cast<int>(f.id - can::id::kStateFd)
                             : static_cast<int>((f.id - can::id::kStateClassic) / 4);
      can::FingerStateMsg m =
          heard.fingers[static_cast<std::size_t>(finger)].value_or(can::FingerStateMsg{});
      if (can::decode_state(f, m) == can::DecodeStatus::kOk) {
        heard.fingers[static_cast<std::size_t>(finger)] = m;
      }
      return;
    }
    case can::MessageType::kBusError: {
      can::BusErrorInfo e;
      can::decode_bus_error(f, e);
      ++heard.error_frames;
      if (e.error_passive) ++heard.error_passive;
      if (e.bus_off) ++heard.bus_off;
      return;
    }
    default:
      return;
  }
}

// listens until done() or the timeout; true when done() came true
template <class Done>
bool listen(can::SocketCanTransport& bus, Heard& heard, double timeout, Done done) {
  can::SteadyClock clock;
  const double deadline = clock.now() + timeout;
  for (;;) {
    const double left = deadline - clock.now();
    if (left <= 0) return done();
    can::Frame f;
    const can::IoStatus s = bus.receive(f, left);
    if (s == can::IoStatus::kError) {
      throw can::CanError(fmt::format("CAN interface {} failed while listening (errno {})",
                                      bus.iface(), bus.last_errno()));
    }
    if (s == can::IoStatus::kOk) note(heard, f);
    if (done()) return true;
  }
}

std::unique_ptr<can::SocketCanTransport> open_bus(const HandOptions& o) {
  can::SocketCanOptions options;
  options.fd = !o.classic;
  return std::make_unique<can::SocketCanTransport>(o.iface, options);
}

void print_status(std::ostream& out, const std::string& iface, const Heard& heard) {
  const can::StatusMsg& s = *heard.status;
  out << fmt::format(
      "hand on {}: {}, last fault {}, protocol {}, {} CAN, {} Hz, command watchdog "
      "{} ms\n",
      iface, can::to_string(s.mode), can::to_string(s.last_fault), s.version,
      s.bus == can::BusMode::kFd ? "FD" : "classic", s.rate_hz, s.command_timeout_ms);
  const HandModel& model = default_hand_model();
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (int f = 0; f < kMaxFingers; ++f) {
    const auto& m = heard.fingers[static_cast<std::size_t>(f)];
    if (!m) continue;
    const std::string name = f < model.finger_count() ? model.finger(f).name : fmt::format("{}", f);
    out << fmt::format("  {:<7} q {:7.2f} {:7.2f} {:7.2f} deg   tau {:7.3f} {:7.3f} {:7.3f} Nm\n",
                       name, m->q[0] * kDeg, m->q[1] * kDeg, m->q[2] * kDeg, m->tau[0], m->tau[1],
                       m->tau[2]);
  }
  if (heard.error_frames > 0) {
    out << fmt::format("  bus errors: {} error frames ({} error passive, {} bus-off)\n",
                       heard.error_frames, heard.error_passive, heard.bus_off);
  }
}

void run_status(CliContext& ctx, const HandOptions& o) {
  auto bus = open_bus(o);
  Heard heard;
  // a status frame comes every 100 ms; wait for it and for a state after it
  listen(*bus, heard, o.timeout_ms * 1e-3,
         [&] { return heard.status && heard.fingers[0].has_value() && heard.frames > 12; });
  if (!heard.status) {
    ctx.err << fmt::format(
        "graspctl: no status frame from the hand on {} within {} ms ({} other frames heard); is "
        "it powered, on this bus, in {} mode?\n",
        o.iface, o.timeout_ms, heard.frames, o.classic ? "classic" : "CAN FD");
    ctx.status = kExitFailure;
    return;
  }
  print_status(ctx.out, o.iface, heard);
  ctx.status = kExitOk;
}

// sends frames, then waits for a status frame that shows the mode wanted
void run_change(CliContext& ctx, const HandOptions& o, const char* verb, can::HandMode wanted) {
  auto bus = open_bus(o);
  can::Frame f;
  if (wanted == can::HandMode::kEstop) {
    can::encode_stop(can::StopMsg{can::StopSource::kHost, can::StopReason::kOperator, 1}, f);
    bus->send(f, 0.1);
  } else if (wanted == can::HandMode::kEnabled) {
    // an enable clears an emergency stop or a fault first: the operator asked for it
    can::encode_control(can::ControlMsg{can::ControlOp::kClear, 1}, f);
    bus->send(f, 0.1);
    can::encode_control(can::ControlMsg{can::ControlOp::kEnable, 2}, f);
    bus->send(f, 0.1);
  } else {
    can::encode_control(can::ControlMsg{can::ControlOp::kDisable, 1}, f);
    bus->send(f, 0.1);
  }
  Heard heard;
  const bool confirmed = listen(*bus, heard, o.timeout_ms * 1e-3,
                                [&] { return heard.status && heard.status->mode == wanted; });
  if (!confirmed) {
    ctx.err << fmt::format(
        "graspctl: sent {} to the hand on {}, but {} within {} ms\n", verb, o.iface,
        heard.status ? fmt::format("it reports {}", can::to_string(heard.status->mode))
                     : std::string("no status frame came back"),
        o.timeout_ms);
    ctx.status = kExitFailure;
    return;
  }
  ctx.out << fmt::format("hand on {}: {}", o.iface, can::to_string(heard.status->mode));
  if (wanted == can::HandMode::kEnabled) {
    ctx.out << fmt::format(" (its motors go limp after {} ms without torque commands)",
                           heard.status->command_timeout_ms);
  }
  ctx.out << "\n";
  ctx.status = kExitOk;
}

CLI::App* hand_subcommand(CLI::App* parent, const char* name, const char* description,
                          const std::shared_ptr<HandOptions>& o) {
  auto* sub = parent->add_subcommand(name, description);
  sub->add_option("--iface", o->iface, "CAN interface of the hand (can0, vcan0, ...)")->required();
  sub->add_flag("--classic", o->classic, "Classic CAN instead of CAN FD");
  sub->add_option("--timeout-ms", o->timeout_ms, "How long to wait for the hand's answer [ms]")
      ->check(CLI::Range(10, 60000));
  return sub;
}

struct EmulatorOptions {
  std::string iface;
  double rate_hz = 0.0;  // 0: the bus mode's default
  bool classic = false;
  bool lockstep = false;
  int watchdog_ms = 0;  // 0: the bus mode's default
  std::string object = "glue_stick";
  int form = 2;
  double offset_x_mm = 0.0;
  double offset_y_mm = 0.0;
  std::uint64_t seed = 1;
  double duration_s = 0.0;  // 0: until interrupted
};

std::atomic<bool> g_emulator_stop{false};
extern "C" void stop_emulator(int /*signal*/) {
  g_emulator_stop.store(true);
}

// the simulated hand (all five fingers, palm held at the pre-grasp pose above the object's
// expected place, fingers open) and the object, served on the bus until interrupted
void run_emulator(CliContext& ctx, const EmulatorOptions& o) {
  const HandModel& hand = default_hand_model();
  const ObjectModel& object = ObjectCatalogue::default_catalogue().get(o.object);
  const can::BusMode bus_mode = o.classic ? can::BusMode::kClassic : can::BusMode::kFd;
  const double rate = o.rate_hz > 0 ? o.rate_hz : (o.classic ? 200.0 : 1000.0);
  if (o.classic && rate > 350.0) {
    throw ConfigError(fmt::format(
        "--rate: {} Hz is beyond classic CAN for a five-finger hand (at most 350 Hz; see "
        "docs/can-protocol.md)",
        rate));
  }
  const double period = 1.0 / rate;
  const double cycles_per_step = period / sim::PhysicsParams{}.step;
  if (std::abs(cycles_per_step - std::round(cycles_per_step)) > 1e-6 || cycles_per_step < 0.5) {
    throw ConfigError(fmt::format(
        "--rate: {} Hz gives a cycle of {:.4f} ms, not a whole multiple of the physics step "
        "({:.4f} ms)",
        rate, period * 1e3, sim::PhysicsParams{}.step * 1e3));
  }
  sim::HeldHandSetup setup;
  setup.hand = &hand;
  setup.object = &object;
  setup.form = o.form;
  setup.offset_x = o.offset_x_mm * 1e-3;
  setup.offset_y = o.offset_y_mm * 1e-3;
  setup.cycle_period = period;
  setup.seed = o.seed;
  sim::HeldHand held(setup);
  sim::SimBackend& simulated = held.backend();

  can::SocketCanOptions options;
  options.fd = !o.classic;
  can::SocketCanTransport bus(o.iface, options);
  can::SteadyClock clock;
  can::EmulatorConfig config;
  config.bus = bus_mode;
  config.rate_hz = rate;
  config.lockstep = o.lockstep;
  config.command_timeout = o.watchdog_ms > 0 ? o.watchdog_ms * 1e-3 : (o.classic ? 0.050 : 0.020);
  std::ostream& err = ctx.err;
  can::HandEmulator emulator(simulated, bus, clock, config,
                             [&err](const char* line) { err << line << std::endl; });

  g_emulator_stop = false;
  std::signal(SIGINT, stop_emulator);
  std::signal(SIGTERM, stop_emulator);
  std::atomic<bool> stop{false};
  ctx.err << fmt::format(
      "hand-emulator: serving the simulated {} with a {} on {} ({} CAN, {:.0f} Hz{}, command "
      "watchdog {:.0f} ms); Ctrl-C ends it\n",
      hand.name(), object.id, o.iface, o.classic ? "classic" : "FD", rate,
      o.lockstep ? ", lockstep" : "", config.command_timeout * 1e3);
  std::thread watcher([&] {
    const auto start = std::chrono::steady_clock::now();
    while (!g_emulator_stop.load()) {
      if (o.duration_s > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
              o.duration_s) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    stop = true;
  });
  emulator.run(stop);
  watcher.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const can::EmulatorCounters& c = emulator.counters();
  ctx.out << fmt::format(
      "hand-emulator: {} cycles, {} commands ({} lost), {} malformed and {} unexpected frames "
      "ignored, {} watchdog trips, {} emergency stops\n",
      c.cycles, c.commands, c.commands_lost, c.malformed, c.unexpected, c.watchdog_trips, c.stops);
  ctx.status = kExitOk;
}

}  // namespace

void add_hand_commands(CLI::App& app, CliContext& ctx) {
  auto* hand = app.add_subcommand(
      "hand", "The real hand over SocketCAN: status, enable, disable, emergency stop");
  hand->require_subcommand(1);
  auto o = std::make_shared<HandOptions>();
  hand_subcommand(hand, "status", "Show the hand's mode, joints and bus errors", o)
      ->callback([&ctx, o] { run_status(ctx, *o); });
  hand_subcommand(hand, "enable", "Clear a stop or fault and enable the motors", o)
      ->callback([&ctx, o] { run_change(ctx, *o, "enable", can::HandMode::kEnabled); });
  hand_subcommand(hand, "disable", "Turn the motors off", o)->callback([&ctx, o] {
    run_change(ctx, *o, "disable", can::HandMode::kDisabled);
  });
  hand_subcommand(hand, "estop", "Emergency stop: motors off until enabled again", o)
      ->callback([&ctx, o] { run_change(ctx, *o, "an emergency stop", can::HandMode::kEstop); });

  auto e = std::make_shared<EmulatorOptions>();
  auto* emu = app.add_subcommand(
      "hand-emulator",
      "Serve the simulated hand (ODE hand and an object) on a CAN interface, as the real hand");
  emu->add_option("--iface", e->iface, "CAN interface to serve on (can0, vcan0, ...)")->required();
  emu->add_option("--rate", e->rate_hz, "Cycle rate [Hz] (default 1000, classic CAN 200)")
      ->check(CLI::Range(1.0, 2000.0));
  emu->add_flag("--classic", e->classic, "Classic CAN instead of CAN FD");
  emu->add_flag("--lockstep", e->lockstep,
                "One cycle per fresh command instead of free-running (for slow machines)");
  emu->add_option("--watchdog-ms", e->watchdog_ms,
                  "Command watchdog deadline [ms] (default 20, classic CAN 50)")
      ->check(CLI::Range(1, 60000));
  emu->add_option("--object", e->object, "Object from the catalogue (default glue_stick)");
  emu->add_option("--form", e->form,
                  "Finger form whose pre-grasp pose the palm holds (2, 3 or 5; default 2)");
  emu->add_option("--offset-x-mm", e->offset_x_mm, "Object's offset from its expected place [mm]");
  emu->add_option("--offset-y-mm", e->offset_y_mm, "Object's offset from its expected place [mm]");
  emu->add_option("--seed", e->seed, "Seeds the torque sensor noise");
  emu->add_option("--duration", e->duration_s, "Stop after this long [s] (default: at Ctrl-C)")
      ->check(CLI::Range(0.0, 1e6));
  emu->callback([&ctx, e] { run_emulator(ctx, *e); });
}

}  // namespace graspctl
