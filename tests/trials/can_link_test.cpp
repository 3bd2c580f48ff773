// Whole trials through the CAN link on the in-process virtual bus: the lockstep emulator and the
// driver add nothing to a trial but the protocol's fixed-point fields (the same TrialResult, to
// the last digit, as the trial through wire_link), a trial through them ends as the in-process
// trial ends, and a fault half-way through the closing ends the trial as an error with the
// fault's name, with zero torque commanded and applied.
#include "trials/can_link.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "controller/errors.hpp"
#include "drivers/socketcan.hpp"
#include "sim/sim_backend.hpp"
#include "tests/support/trial_compare.hpp"

#include <linux/can/error.h>

namespace graspctl {
namespace {

TrialOptions through(HandLink link) {
  TrialOptions o;
  o.hand_link = std::move(link);
  return o;
}

struct Case {
  double offset_x, offset_y;
  std::uint64_t seed;
};
// a centred grasp that succeeds, and an offset one that tilts the glue stick (a failure)
constexpr Case kCases[] = {{0.0, 0.0, 3}, {0.012, -0.004, 11}};

TEST(CanLink, TrialOnTheVirtualBusIsTheWireTrialAndEndsAsTheInProcessTrial) {
  for (const Case& c : kCases) {
    const TrialSpec spec = test::glue_stick_spec(c.offset_x, c.offset_y, c.seed);
    const TrialResult can = run_trial(spec, through(can_link({})));
    EXPECT_NE(can.outcome, Outcome::kError) << can.failure_reason;
    EXPECT_GT(can.metrics.simulated_time, 2.0);
    // the bus, the threads and the lockstep add nothing to the protocol's quantisation
    const TrialResult wire = run_trial(spec, through(wire_link()));
    std::string why;
    EXPECT_TRUE(test::same_result(can, wire, why)) << "seed " << c.seed << ": " << why;
    // which moves the metrics a little from the in-process trial's, and only a little
    const TrialResult local = run_trial(spec);
    test::expect_close_result(can, local, test::Tolerance{}, "seed " + std::to_string(c.seed));
    EXPECT_FALSE(test::same_result(can, local, why));
    std::printf("seed %llu: %s (%s) both ways; through CAN vs in process: %s\n",
                static_cast<unsigned long long>(c.seed), to_string(can.outcome),
                can.failure_reason.c_str(), why.c_str());
  }
}

TEST(CanLink, TrialsSideBySideOnABusyMachineStillReplayExactly) {
  // three links at once, six threads on a machine with fewer cores: every emulator and every
  // trial waits for a core now and then, which the lockstep and the deadlines must absorb
  const TrialSpec spec = test::glue_stick_spec(0.0, 0.0, 3);
  const TrialResult wire = run_trial(spec, through(wire_link()));
  std::vector<TrialResult> results(3);
  std::vector<std::thread> threads;
  for (TrialResult& r : results)
    threads.emplace_back([&r, &spec] { r = run_trial(spec, through(can_link({}))); });
  for (std::thread& t : threads)
    t.join();
  for (const TrialResult& r : results) {
    std::string why;
    EXPECT_TRUE(test::same_result(r, wire, why)) << why;
  }
}

TEST(CanLink, ClassicCanTrialIsTheClassicWireTrial) {
  // classic CAN carries a two-finger hand at 200 Hz, not at the controller's default 1 kHz
  TrialSpec spec = test::glue_stick_spec(0.0, 0.0, 5);
  CanLinkConfig classic;
  classic.bus = can::BusMode::kClassic;
  EXPECT_THROW(run_trial(spec, through(can_link(classic))), can::CanError);
  EXPECT_THROW(run_trial(spec, through(wire_link(can::BusMode::kClassic))), can::CanError);
  spec.params = {{"cycle_period", 0.005}};
  const TrialResult wire = run_trial(spec, through(wire_link(can::BusMode::kClassic)));
  const TrialResult can = run_trial(spec, through(can_link(classic)));
  std::string why;
  EXPECT_TRUE(test::same_result(can, wire, why)) << why;
  EXPECT_GT(can.metrics.simulated_time, 2.0);
}

TEST(CanLink, BadConfigurationIsRefused) {
  const TrialSpec spec = test::glue_stick_spec(0.0, 0.0, 1);
  CanLinkConfig c;
  c.rate_hz = 500.0;  // the simulated hand runs at 1 kHz
  EXPECT_THROW(run_trial(spec, through(can_link(c))), ConfigError);
  c = CanLinkConfig{};
  c.command_timeout = 0.0;
  EXPECT_THROW(run_trial(spec, through(can_link(c))), ConfigError);
  c = CanLinkConfig{};
  c.state_timeout = -1.0;
  EXPECT_THROW(run_trial(spec, through(can_link(c))), can::CanError);
  c = CanLinkConfig{};
  c.iface = "nosuchcan7";
  EXPECT_THROW(run_trial(spec, through(can_link(c))), can::CanError);
}

// What the test sees of a link that lives inside run_trial: the link, the simulated hand, and a
// third node on the bus that hears every frame from the moment it connects.
struct Probe {
  CanLink* link = nullptr;
  sim::SimBackend* simulated = nullptr;
  std::unique_ptr<can::VirtualEndpoint> sniffer;
  double close_start = -1.0;  // trial time the closing began [s]
  double fault_at = -1.0;     // trial time the fault was made [s]
  // made the fault: called once, from the observer, half-way through the closing
  std::function<void(Probe&)> make_fault;
  // runs as run_trial ends, while the simulated hand and the link still exist
  std::function<void(Probe&)> at_end;
};

// the controller's backend: a CanLink, watched by a Probe
class Probed final : public HandBackend {
 public:
  Probed(HandBackend& simulated, Probe& probe, const CanLinkConfig& config)
      : link_(std::make_unique<CanLink>(simulated, config)), probe_(probe) {
    probe_.link = link_.get();
    probe_.simulated = dynamic_cast<sim::SimBackend*>(&simulated);
  }
  ~Probed() override {
    if (probe_.at_end) probe_.at_end(probe_);
    // the sniffer is a node of the link's bus, which goes with the link: it must not outlive it
    probe_.sniffer.reset();
    probe_.link = nullptr;
    probe_.simulated = nullptr;
  }
  const HandModel& model() const noexcept override { return link_->model(); }
  double cycle_period() const noexcept override { return link_->cycle_period(); }
  BackendStatus read(HandState& out) noexcept override { return link_->read(out); }
  BackendStatus write(const TorqueCommand& c) noexcept override { return link_->write(c); }
  BackendStatus wait_next_cycle() noexcept override { return link_->wait_next_cycle(); }
  FaultReport fault() const noexcept override { return link_->fault(); }

 private:
  std::unique_ptr<CanLink> link_;
  Probe& probe_;
};

constexpr double kFaultAfter = 0.05;  // into the closing [s]; the first contact comes later

TrialOptions probed(Probe& probe, const CanLinkConfig& config) {
  TrialOptions o;
  o.hand_link = [&probe, config](HandBackend& simulated) -> std::unique_ptr<HandBackend> {
    return std::make_unique<Probed>(simulated, probe, config);
  };
  o.observer = [&probe](const TrialCycle& c) {
    if (c.stage == TrialStage::kClose && probe.close_start < 0) probe.close_start = c.time;
    if (probe.close_start >= 0 && probe.fault_at < 0 && c.time - probe.close_start >= kFaultAfter) {
      // still closing: no finger has touched yet
      EXPECT_EQ(c.stage, TrialStage::kClose);
      probe.fault_at = c.time;
      probe.sniffer = probe.link->virtual_bus()->connect();
      probe.make_fault(probe);
    }
  };
  return o;
}

// the command frames the sniffer heard, decoded, in order
std::vector<can::CommandMsg> commands_heard(can::VirtualEndpoint& sniffer, int& states_heard) {
  std::vector<can::CommandMsg> out;
  states_heard = 0;
  can::Frame f;
  while (sniffer.receive(f, 0.0) == can::IoStatus::kOk) {
    const can::MessageType t = can::classify(f);
    if (t == can::MessageType::kStateFd) ++states_heard;
    if (t != can::MessageType::kCommandFd) continue;
    can::CommandMsg m;
    if (can::decode_command(f, m) == can::DecodeStatus::kOk) out.push_back(m);
  }
  return out;
}

bool zero_torque(const can::CommandMsg& m) {
  for (const auto& finger : m.tau) {
    for (double t : finger) {
      if (t != 0.0) return false;
    }
  }
  return true;
}

TEST(CanLink, BusOffHalfWayThroughTheClosingEndsTheTrialAndLeavesTheHandSafe) {
  Probe probe;
  probe.make_fault = [](Probe& p) {
    can::Frame e;
    e.error = true;
    e.len = 8;
    e.id = CAN_ERR_BUSOFF;
    p.link->virtual_bus()->inject(e);
  };
  bool checked = false;
  probe.at_end = [&checked](Probe& p) {
    // the driver answered the fault with zero torque, motors off; wait until the hand has
    // stepped on that command (its state frame): what it applied is then safe to read
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    std::vector<can::CommandMsg> heard;
    int states = 0;
    while (states == 0 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      int s = 0;
      const std::vector<can::CommandMsg> now = commands_heard(*p.sniffer, s);
      heard.insert(heard.end(), now.begin(), now.end());
      states += s;
    }
    ASSERT_GT(states, 0) << "the hand did not step on the driver's safe command";
    ASSERT_FALSE(heard.empty());
    for (const can::CommandMsg& m : heard) {
      EXPECT_FALSE(m.enable) << "command " << m.seq << " after the bus-off";
      EXPECT_TRUE(zero_torque(m)) << "command " << m.seq << " after the bus-off";
    }
    EXPECT_TRUE(p.simulated->applied_torque().isZero());
    EXPECT_EQ(p.link->driver().counters().bus_off, 1u);
    p.link->stop_emulator();
    EXPECT_TRUE(p.simulated->applied_torque().isZero());
    EXPECT_EQ(p.link->emulator().counters().watchdog_trips, 0u);
    checked = true;
  };
  const TrialResult r = run_trial(test::glue_stick_spec(0.0, 0.0, 3), probed(probe, {}));
  ASSERT_GT(probe.fault_at, 0.0);
  EXPECT_TRUE(checked);
  EXPECT_EQ(r.outcome, Outcome::kError);
  EXPECT_EQ(r.failure_reason, "bus_error");
  // it ended in the next cycle
  EXPECT_NEAR(r.metrics.simulated_time, probe.fault_at, 1e-9);
  EXPECT_TRUE(std::isnan(r.metrics.first_contact_time));
}

TEST(CanLink, StoppedEmulatorHalfWayThroughTheClosingEndsTheTrialAsStaleState) {
  Probe probe;
  CanLinkConfig config;
  config.state_timeout = 0.5;  // short, to keep the test short; still far beyond a cycle
  double stopped_at = 0.0;
  probe.make_fault = [&stopped_at](Probe& p) {
    p.link->stop_emulator();
    stopped_at = p.link->driver().last_state_time();
    // the emulator went limp as it stopped: zero torque applied, motors off
    EXPECT_TRUE(p.simulated->applied_torque().isZero());
    EXPECT_EQ(p.link->emulator().mode(), can::HandMode::kDisabled);
    EXPECT_FALSE(p.link->emulator_running());
  };
  bool checked = false;
  probe.at_end = [&](Probe& p) {
    const can::CanHandBackend& d = p.link->driver();
    EXPECT_EQ(d.fault().code, FaultCode::kStaleState);
    EXPECT_EQ(d.counters().watchdog_trips, 1u);
    // the watchdog fired within its deadline (plus a scheduler's delay), not before it
    const double silent = d.fault().time - stopped_at;
    EXPECT_GE(silent, config.state_timeout);
    EXPECT_LT(silent, config.state_timeout + 0.5);
    // after the trip the driver commanded zero torque with the motors off
    int states = 0;
    const std::vector<can::CommandMsg> heard = commands_heard(*p.sniffer, states);
    EXPECT_EQ(states, 0);         // the hand is silent
    ASSERT_GE(heard.size(), 2u);  // the trial's last command, then the safe one
    EXPECT_TRUE(heard.front().enable);
    EXPECT_FALSE(heard.back().enable);
    EXPECT_TRUE(zero_torque(heard.back()));
    checked = true;
  };
  const TrialResult r = run_trial(test::glue_stick_spec(0.0, 0.0, 3), probed(probe, config));
  ASSERT_GT(probe.fault_at, 0.0);
  EXPECT_TRUE(checked);
  EXPECT_EQ(r.outcome, Outcome::kError);
  EXPECT_EQ(r.failure_reason, "stale_state");
  EXPECT_NEAR(r.metrics.simulated_time, probe.fault_at, 1e-9);
}

}  // namespace
}  // namespace graspctl
