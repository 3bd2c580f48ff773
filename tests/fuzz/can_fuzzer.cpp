// Fuzz target: every CAN frame decoder of the hand's protocol (classic and FD, the hand fault and
// emergency stop frames, the controller's error frames), and what the two ends of the link do
// with whatever arrives: the host's driver (CanHandBackend: start, read, write, the next cycle,
// recover) and the hand emulator, both on a virtual bus with a manual clock.
//
// The input is a program of steps. Its first byte picks the bus mode; then each step is one byte
// of operation followed, for the frame operations, by a frame: flags (bit 0 FD, bit 1 bit-rate
// switch, bit 2 error frame, bit 3 extended identifier), the identifier (2 bytes, little-endian),
// the length (clamped to 64, as the SocketCAN transport does) and that many data bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "drivers/can_hand_backend.hpp"
#include "drivers/can_protocol.hpp"
#include "drivers/clock.hpp"
#include "drivers/hand_emulator.hpp"
#include "drivers/virtual_bus.hpp"
#include "protocol/data_files.hpp"
#include "tests/drivers/test_hand.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace graspctl;
using namespace graspctl::can;

Frame take_frame(fuzz::Input& in) {
  Frame f;
  const std::uint8_t flags = in.byte();
  f.fd = (flags & 1u) != 0;
  f.brs = f.fd && (flags & 2u) != 0;
  f.error = (flags & 4u) != 0;
  f.id = in.byte();
  f.id |= static_cast<std::uint32_t>(in.byte()) << 8;
  if ((flags & 8u) != 0 && !f.error) f.id |= 0x80000000u;
  const int len = in.byte();
  f.len = static_cast<std::uint8_t>(len > kMaxFdPayload ? kMaxFdPayload : len);
  for (int i = 0; i < f.len; ++i)
    f.data[static_cast<std::size_t>(i)] = in.byte();
  return f;
}

void require(bool condition) {
  if (!condition) std::abort();
}

// a message that decode accepted from f, encoded again, decodes to the same message
template <typename Msg, typename Encode, typename Same>
void round_trips(const Frame& f, DecodeStatus (*decode)(const Frame&, Msg&) noexcept,
                 Encode&& encode, Same&& same) {
  Msg msg;
  if (decode(f, msg) != DecodeStatus::kOk) return;
  Frame out;
  encode(msg, out);
  Msg again;
  require(decode(out, again) == DecodeStatus::kOk && same(msg, again));
}

// what each decoder accepted, encoded again, decodes to the same message
void round_trip(BusMode bus, const Frame& f) {
  FingerStateMsg state;
  if (decode_state(f, state) == DecodeStatus::kOk && f.fd) {
    Frame out[3];
    require(encode_state(bus, state, out) >= 1);
    FingerStateMsg again;
    if (bus == BusMode::kFd) {
      require(decode_state(out[0], again) == DecodeStatus::kOk);
      require(again.seq == state.seq && again.q == state.q && again.dq == state.dq &&
              again.tau == state.tau && again.mode == state.mode && again.finger == state.finger);
    }
  }
  round_trips<CommandMsg>(
      f, decode_command,
      [&](const CommandMsg& m, Frame& out) {
        encode_command(f.fd ? BusMode::kFd : BusMode::kClassic, m, out);
      },
      [](const CommandMsg& a, const CommandMsg& b) {
        bool same = a.seq == b.seq && a.enable == b.enable && a.finger_count == b.finger_count &&
                    a.finger == b.finger;
        for (int i = 0; i < a.finger_count; ++i)
          same = same && a.tau[static_cast<std::size_t>(i)] == b.tau[static_cast<std::size_t>(i)];
        return same;
      });
  round_trips<ControlMsg>(
      f, decode_control, encode_control,
      [](const ControlMsg& a, const ControlMsg& b) { return a.op == b.op && a.token == b.token; });
  round_trips<StatusMsg>(
      f, decode_status, encode_status, [](const StatusMsg& a, const StatusMsg& b) {
        return a.mode == b.mode && a.last_fault == b.last_fault && a.bus == b.bus &&
               a.rate_hz == b.rate_hz && a.command_timeout_ms == b.command_timeout_ms;
      });
  round_trips<StopMsg>(f, decode_stop, encode_stop, [](const StopMsg& a, const StopMsg& b) {
    return a.source == b.source && a.reason == b.reason && a.counter == b.counter;
  });
  round_trips<HandFaultMsg>(f, decode_hand_fault, encode_hand_fault,
                            [](const HandFaultMsg& a, const HandFaultMsg& b) {
                              return a.fault == b.fault && a.finger == b.finger && a.seq == b.seq;
                            });
  BusErrorInfo error;
  require((decode_bus_error(f, error) == DecodeStatus::kOk) == f.error);
  const double t = frame_time(f, BitTiming{});
  require(t > 0.0 && t < 1e-3);
  require(to_string(classify(f)) != nullptr);
}

// receive queue of each endpoint [frames]: more than one input's steps can fill
constexpr std::size_t kQueue = 512;

// the two ends of the link, each on a bus of its own, with a listener that takes what they send
struct Link {
  explicit Link(BusMode bus)
      : host_bus(clock, kQueue), hand_bus(clock, kQueue), hand(default_hand_model()) {
    host_end = host_bus.connect();
    host_sink = host_bus.connect();
    hand_end = hand_bus.connect();
    hand_sink = hand_bus.connect();
    CanBackendConfig config = default_config(bus);
    config.connect_timeout = 0.01;
    host = std::make_unique<CanHandBackend>(default_hand_model(), *host_end, clock, config);
    EmulatorConfig emulated;
    emulated.bus = bus;
    emulator = std::make_unique<HandEmulator>(hand, *hand_end, clock, emulated);
  }
  void drain_sinks() {
    Frame f;
    while (host_sink->receive(f, 0.0) == IoStatus::kOk) {
    }
    while (hand_sink->receive(f, 0.0) == IoStatus::kOk) {
    }
  }

  ManualClock clock;
  VirtualBus host_bus;
  VirtualBus hand_bus;
  test::TestHand hand;
  std::unique_ptr<VirtualEndpoint> host_end, host_sink, hand_end, hand_sink;
  std::unique_ptr<CanHandBackend> host;
  std::unique_ptr<HandEmulator> emulator;
};

void step(Link& link, std::uint8_t op, fuzz::Input& in, BusMode bus) {
  switch (op % 12) {
    case 0:
    case 1:
    case 2: {
      const Frame f = take_frame(in);
      round_trip(bus, f);
      link.host->process(f);
      return;
    }
    case 3: {
      const Frame f = take_frame(in);
      round_trip(bus, f);
      link.host_bus.inject(f);  // received in the host's next read or wait
      return;
    }
    case 4:
    case 5: {
      const Frame f = take_frame(in);
      round_trip(bus, f);
      link.emulator->process(f);
      return;
    }
    case 6: {
      HandState state;
      (void)link.host->read(state);
      return;
    }
    case 7: {
      TorqueCommand command;
      command.finger_count = link.host->model().finger_count();
      command.tau.setConstant((in.byte() - 128) * 0.01);
      (void)link.host->write(command);
      return;
    }
    case 8:
      (void)link.host->wait_next_cycle();
      return;
    case 9:
      try {
        link.host->start();
      } catch (const Error&) {
        // no hand answered in time: refused with a message
      }
      return;
    case 10:
      if (in.byte() & 1u)
        (void)link.host->recover();
      else
        (void)link.host->emergency_stop();
      return;
    default:
      link.clock.advance(in.byte() * 1e-4);
      link.emulator->poll();
      link.emulator->cycle();
      return;
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  (void)default_hand_model();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const BusMode bus = (in.byte() & 1u) != 0 ? BusMode::kClassic : BusMode::kFd;
  Link link(bus);
  // a bounded number of steps: a long input must not make one run slow
  for (int n = 0; n < 256 && !in.empty(); ++n) {
    step(link, in.byte(), in, bus);
    link.drain_sinks();
  }
  return 0;
}
