// On a real kernel CAN bus (vcan0, inside qemu): the simulated hand (ODE hand and a glue stick)
// served by the hand emulator, closed on the object by the grasp controller through the CAN
// driver, must end where the same closing ends in process, with the same seed: the same fingers
// on the object, the object in the same place, the same grasp phase.
#include <gtest/gtest.h>
#include <net/if.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <thread>

#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "drivers/can_hand_backend.hpp"
#include "drivers/hand_emulator.hpp"
#include "drivers/socketcan.hpp"
#include "sim/object_catalogue.hpp"
#include "sim/scene.hpp"
#include "sim/sim_backend.hpp"

namespace graspctl::can {
namespace {

constexpr const char* kIface = "vcan0";
constexpr int kCycles = 900;        // 0.9 s at 1 kHz
constexpr int kCloseAt = 100;       // the fingers start closing after 0.1 s
constexpr std::uint64_t kSeed = 8;  // sensor noise

struct World {
  explicit World(double offset_x)
      : object(sim::ObjectCatalogue::default_catalogue().get("glue_stick")),
        plan(make_plan(object)),
        scene(setup(plan, object, offset_x)),
        simulated(scene, 0.001, sim::SensorParams{0.01, kSeed}) {}

  static GraspPlan make_plan(const sim::ObjectModel& object) {
    ExpectedObject expected;
    expected.radius = 0.5 * object.grasp_width;
    expected.height = object.height;
    expected.grasp_height = object.grasp_height;
    return plan_grasp(HandModel::default_model(), 2, Approach::kTop, expected);
  }
  static sim::SceneSetup setup(const GraspPlan& plan, const sim::ObjectModel& object,
                               double offset_x) {
    sim::SceneSetup s;
    s.hand = &HandModel::default_model();
    s.world_T_palm = plan.object_T_palm;
    s.q_initial = plan.open_posture();
    s.object = &object;
    s.world_T_object = Eigen::Translation3d(offset_x, 0, 0) * Eigen::Isometry3d::Identity();
    return s;
  }

  const sim::ObjectModel& object;
  GraspPlan plan;
  sim::Scene scene;
  sim::SimBackend simulated;
};

struct Closing {
  int cycles = 0;
  GraspPhase phase = GraspPhase::kOpen;
  std::string ended;
};

// the grasp controller closing the fingers through any backend
Closing close_through(HandBackend& backend, const World& world) {
  GraspController controller(HandModel::default_model(), world.plan, Strategy::kAdaptive,
                             ControllerParams{});
  const Eigen::Vector3d world_g(0, 0, -9.81);
  controller.set_gravity(world.plan.object_T_palm.linear().transpose() * world_g);
  HandState s;
  TorqueCommand cmd;
  Closing c;
  for (; c.cycles < kCycles; ++c.cycles) {
    if (backend.read(s) != BackendStatus::kOk) {
      c.ended = backend.fault().message.data();
      break;
    }
    if (c.cycles == kCloseAt) controller.start_closing(s.time);
    controller.step(s, cmd);
    if (backend.write(cmd) != BackendStatus::kOk ||
        backend.wait_next_cycle() != BackendStatus::kOk) {
      c.ended = backend.fault().message.data();
      break;
    }
  }
  c.phase = controller.phase();
  return c;
}

TEST(VcanSim, GraspControllerThroughCanEndsWhereTheInProcessRunEnds) {
  if (::if_nametoindex(kIface) == 0) GTEST_SKIP() << kIface << " does not exist here";
  for (const double offset : {0.015}) {
    World local(offset);
    const Closing in_process = close_through(local.simulated, local);
    ASSERT_EQ(in_process.cycles, kCycles) << in_process.ended;

    World served(offset);
    SteadyClock clock;
    SocketCanTransport hand_bus(kIface);
    EmulatorConfig ec;
    ec.lockstep = true;  // without KVM the machine is slow: the replay must not depend on speed
    ec.command_timeout = 5.0;
    HandEmulator emulator(served.simulated, hand_bus, clock, ec,
                          [](const char* line) { std::fprintf(stderr, "%s\n", line); });
    std::atomic<bool> stop{false};
    std::thread serve([&] { emulator.run(stop); });
    CanBackendConfig bc;
    bc.state_timeout = 2.0;
    auto driver = open_can_backend(std::string("can:") + kIface, HandModel::default_model(), bc);
    driver->start();
    const Closing through_can = close_through(*driver, served);
    stop = true;
    serve.join();
    ASSERT_EQ(through_can.cycles, kCycles) << through_can.ended;
    EXPECT_EQ(driver->counters().states_lost, 0u);
    EXPECT_EQ(emulator.counters().commands_lost, 0u);

    // the same physics, up to the quantisation of the frames
    EXPECT_EQ(through_can.phase, in_process.phase);
    for (int f = 0; f < 5; ++f) {
      EXPECT_EQ(served.scene.finger_contacts()[static_cast<std::size_t>(f)].touching,
                local.scene.finger_contacts()[static_cast<std::size_t>(f)].touching)
          << "finger " << f << ", offset " << offset;
    }
    const Eigen::Vector3d d =
        served.scene.object_pose().translation() - local.scene.object_pose().translation();
    EXPECT_LT(d.norm(), 0.002) << "offset " << offset;
    std::printf(
        "vcan0 sim, offset %.0f mm: phase %s both ways, object %.2f mm apart, "
        "fingers on the object: %d %d\n",
        offset * 1e3, to_string(through_can.phase), d.norm() * 1e3,
        local.scene.finger_contacts()[0].touching, local.scene.finger_contacts()[1].touching);
  }
}

}  // namespace
}  // namespace graspctl::can
