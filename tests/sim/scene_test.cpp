// The simulated world and SimBackend: the hand is built where its model says, the joints keep
// their limits and the tendon its coupling, objects stand on the table, the torque sensors read
// command plus contact load plus noise, and the same inputs replay exactly, also in threads.
// Fingers are driven here by a joint-space PD written in the test (the controller is not used).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <thread>

#include "controller/errors.hpp"
#include "protocol/data_files.hpp"
#include "sim/object_catalogue.hpp"
#include "sim/ode_scene.hpp"
#include "sim/ode_support.hpp"
#include "sim/sim_backend.hpp"
#include "tests/sim/scene_helpers.hpp"

namespace graspctl::sim {
namespace {

using test::palm_down;
using test::pd;
using test::posture;
using test::tilt_of;

TEST(Scene, HandIsBuiltWhereItsModelSays) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 40; ++trial) {
    FingerMatrix q = FingerMatrix::Zero();
    for (int f = 0; f < default_hand_model().finger_count(); ++f) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        const JointLimits& lim = default_hand_model().finger(f).joints[static_cast<std::size_t>(j)];
        q(j, f) = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
      }
    }
    SceneSetup setup;
    setup.hand = &default_hand_model();
    setup.world_T_palm = palm_down(0.3 + 0.1 * trial / 40.0, 0.01 * trial);
    setup.q_initial = q;
    const OdeScene scene(setup);
    FingerMatrix q_read, dq_read;
    scene.joint_state(q_read, dq_read);
    EXPECT_LT((q_read - q).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_EQ(dq_read.cwiseAbs().maxCoeff(), 0.0);
    for (int f = 0; f < default_hand_model().finger_count(); ++f) {
      const auto frames = finger_frames(default_hand_model(), f, setup.world_T_palm, q.col(f));
      EXPECT_LT((scene.fingertip(f) - frames[3].translation()).norm(), 1e-9);
      EXPECT_LT(std::abs(scene.coupling_error(f)), 1e-9);
    }
    EXPECT_LT((scene.palm_pose().matrix() - setup.world_T_palm.matrix()).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

TEST(Scene, PalmFollowsTheScriptedPathExactly) {
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = palm_down(0.3);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  OdeScene scene(setup);
  Eigen::Isometry3d target = palm_down(0.25, 0.02);
  target.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  scene.move_palm_to(target, 200);
  FingerMatrix q, dq;
  for (int i = 0; i < 199; ++i) {
    scene.joint_state(q, dq);
    ASSERT_EQ(scene.step(pd(q, dq, setup.q_initial)), PhysicsStatus::kOk);
  }
  EXPECT_GT((scene.palm_pose().translation() - target.translation()).norm(), 1e-5);
  scene.joint_state(q, dq);
  scene.step(pd(q, dq, setup.q_initial));
  EXPECT_LT((scene.palm_pose().translation() - target.translation()).norm(), 1e-6);
  EXPECT_LT((scene.palm_pose().linear() - target.linear()).norm(), 1e-6);
  // every finger rode along (each hangs from a mount of its own that moves as the palm does)
  scene.joint_state(q, dq);
  for (int f = 0; f < default_hand_model().finger_count(); ++f) {
    const auto frames = finger_frames(default_hand_model(), f, scene.palm_pose(), q.col(f));
    EXPECT_LT((scene.fingertip(f) - frames[3].translation()).norm(), 2e-4) << f;
  }
  // it stays there
  for (int i = 0; i < 100; ++i) {
    scene.joint_state(q, dq);
    scene.step(pd(q, dq, setup.q_initial));
  }
  EXPECT_LT((scene.palm_pose().translation() - target.translation()).norm(), 1e-6);
}

TEST(Scene, EveryCatalogueObjectStandsStillOnTheTable) {
  for (const ObjectModel& o : ObjectCatalogue::default_catalogue().objects()) {
    SceneSetup setup;
    setup.hand = &default_hand_model();
    setup.world_T_palm = palm_down(0.6);
    setup.q_initial = posture(0.0, 0.3, 0.3);
    setup.object = &o;
    OdeScene scene(setup);
    FingerMatrix q, dq;
    for (int i = 0; i < 1000; ++i) {
      scene.joint_state(q, dq);
      ASSERT_EQ(scene.step(pd(q, dq, setup.q_initial)), PhysicsStatus::kOk) << o.id;
    }
    const Eigen::Isometry3d pose = scene.object_pose();
    EXPECT_LT(pose.translation().norm(), 0.002) << o.id;
    EXPECT_LT(tilt_of(pose), 0.02) << o.id;
    EXPECT_TRUE(scene.object_on_table()) << o.id;
    EXPECT_LT(scene.object_velocity().norm(), 0.01) << o.id;
  }
}

// the rows of the last step's constraint system: the hand's joints, and a contact's rows by the
// bodies it joins; the clearance says when no posture of the fingers can reach the object
TEST(Scene, StepLoadCountsTheRowsAndClearanceTheHandsReach) {
  const ObjectModel& stick = ObjectCatalogue::default_catalogue().get("glue_stick");
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = palm_down(0.6);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  setup.fingers = {0, 1, 2};
  setup.object = &stick;
  OdeScene scene(setup);
  FingerMatrix q, dq;
  for (int i = 0; i < 50; ++i) {
    scene.joint_state(q, dq);
    ASSERT_EQ(scene.step(pd(q, dq, setup.q_initial)), PhysicsStatus::kOk);
  }
  const StepLoad& load = scene.step_load();
  EXPECT_EQ(load.fingers, 3);
  EXPECT_EQ(load.finger_object + load.finger_other + load.palm_object, 0);
  EXPECT_GE(load.object_table, 1);
  EXPECT_EQ(load.rows(),
            3 * StepLoad::kJointRowsPerFinger + load.object_table * StepLoad::kRigidContactRows);
  EXPECT_EQ(scene.contact_count(), load.object_table);
  // 0.6 m up, the fingers (about 0.12 m long) cannot reach the stick, and the whole hand is
  // above it; a path down to it can reach it
  EXPECT_GT(scene.hand_clearance(Eigen::Vector3d::Zero()), 0.2);
  EXPECT_GT(scene.height_above_object(), 0.3);
  EXPECT_LT(scene.hand_clearance(Eigen::Vector3d(0, 0, -0.55)), 0.0);
  // straight fingers pressed onto the table add soft rows
  SceneSetup low = setup;
  low.world_T_palm = palm_down(0.08);
  low.q_initial = posture(0.0, 0.0, 0.0);
  OdeScene pressed(low);
  for (int i = 0; i < 200 && pressed.step_load().finger_other == 0; ++i) {
    pressed.joint_state(q, dq);
    ASSERT_EQ(pressed.step(pd(q, dq, low.q_initial)), PhysicsStatus::kOk);
  }
  EXPECT_GT(pressed.step_load().finger_other, 0);
  EXPECT_LT(pressed.hand_clearance(Eigen::Vector3d::Zero()), 0.0);
  EXPECT_LT(pressed.height_above_object(), 0.0);
}

// the palm lowered onto the stick's top touches it: its contacts are among the object's contacts
// (finger -1), their normals pointing down into the stick, as a grasp's quality reads them
TEST(Scene, ThePalmsContactsWithTheObjectAreAmongItsContacts) {
  const ObjectModel& stick = ObjectCatalogue::default_catalogue().get("glue_stick");
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = palm_down(0.3);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  setup.fingers = {0, 1};
  setup.object = &stick;
  OdeScene scene(setup);
  scene.move_palm_to(palm_down(0.0), 2000);
  FingerMatrix q, dq;
  for (int i = 0; i < 2000 && scene.step_load().palm_object == 0; ++i) {
    scene.joint_state(q, dq);
    ASSERT_EQ(scene.step(pd(q, dq, setup.q_initial)), PhysicsStatus::kOk);
  }
  ASSERT_GT(scene.step_load().palm_object, 0);
  int palm = 0;
  for (const ObjectContact& c : scene.object_contacts()) {
    if (c.finger != -1) continue;
    ++palm;
    EXPECT_GT(-c.normal.z(), 0.9) << c.normal.transpose();
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
    EXPECT_GT(c.friction, 0.0);
    EXPECT_GT(c.torsion, 0.0);
    EXPECT_GT(c.point.z(), 0.5 * stick.height) << "on the stick's top";
  }
  EXPECT_EQ(palm, scene.step_load().palm_object);
}

TEST(Scene, JointsRespectTheirLimitsAndTheTendonTheCoupling) {
  SceneSetup setup;
  setup.hand = &default_hand_model();
  // one finger, so that no other finger is in its way
  const int index = default_hand_model().finger_index("index");
  setup.fingers = {index};
  setup.world_T_palm = palm_down(0.3);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  OdeScene scene(setup);
  FingerMatrix q, dq;
  // full torque beyond every upper limit
  FingerMatrix tau = FingerMatrix::Zero();
  for (int j = 0; j < kDofPerFinger; ++j)
    tau(j, index) =
        default_hand_model().finger(index).joints[static_cast<std::size_t>(j)].max_torque;
  double worst_coupling = 0.0;
  for (int i = 0; i < 1000; ++i) {
    scene.step(tau);
    worst_coupling = std::max(worst_coupling, std::abs(scene.coupling_error(index)));
  }
  scene.joint_state(q, dq);
  for (int f : {index}) {
    for (int j = 0; j < kDofPerFinger; ++j) {
      const JointLimits& lim = default_hand_model().finger(f).joints[static_cast<std::size_t>(j)];
      EXPECT_LT(q(j, f), lim.upper + 0.03) << f << " " << j;
      EXPECT_GT(q(j, f), lim.upper - 0.03) << f << " " << j;
    }
  }
  // the tendon's gear holds the coupling within the step: under a full medial torque the
  // distal joint lags by less than 0.02 rad while it accelerates (0.0086 measured), and not
  // at all once at the stop
  EXPECT_LT(worst_coupling, 0.02);
  EXPECT_LT(std::abs(scene.coupling_error(index)), 1e-3);
  // a PD holds a posture, the distal joint follows the medial one
  const FingerMatrix target = posture(0.1, 0.5, 0.6);
  for (int i = 0; i < 2000; ++i) {
    scene.joint_state(q, dq);
    scene.step(pd(q, dq, target, 3.0, 0.03));
  }
  scene.joint_state(q, dq);
  EXPECT_LT((q.col(index) - target.col(index)).cwiseAbs().maxCoeff(), 0.03);
  EXPECT_LT(std::abs(scene.coupling_error(index)), 0.01);
}

// a heavy block beside the index fingertip, on the thumb's side: flexing the index presses its
// fingertip against the block's face; the palm faces down, the index alone is mounted
struct PressFixture {
  ObjectModel block;
  SceneSetup setup;
  int index = default_hand_model().finger_index("index");
  PressFixture() {
    setup.hand = &default_hand_model();
    setup.fingers = {index};
    setup.q_initial = posture(0.0, 0.3, 0.3);
    setup.world_T_palm = palm_down(0.2);
    const auto frames =
        finger_frames(default_hand_model(), index, setup.world_T_palm, setup.q_initial.col(index));
    const Eigen::Vector3d tip = frames[3].translation();
    // the block's +x face 3 mm from the fingertip sphere
    const double face = tip.x() - default_hand_model().finger(index).tip_radius - 0.003;
    block.id = "block";
    block.mass = 5.0;
    block.friction = 1.0;
    ObjectPart p;
    p.shape = Shape::kBox;
    p.size = {0.1, 0.2, 0.15};
    p.base_T_part.translation() = Eigen::Vector3d(0, 0, 0.075);
    block.parts = {p};
    block.height = 0.15;
    setup.object = &block;
    setup.world_T_object = Eigen::Translation3d(face - 0.05, 0, 0) * Eigen::Isometry3d::Identity();
  }
};

TEST(SimBackend, TorqueSensorsReadCommandPlusContactLoadPlusNoise) {
  PressFixture fx;
  OdeScene scene(fx.setup);
  SimBackend backend(scene, 0.001, SensorParams{kTorqueSensorNoise, 7});
  const int index = fx.index;
  HandState s;
  TorqueCommand cmd;
  cmd.finger_count = default_hand_model().finger_count();
  // free motion first: the reading minus the command is the sensor noise
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int i = 0; i < 300; ++i) {
    ASSERT_EQ(backend.read(s), BackendStatus::kOk);
    cmd.tau = pd(s.q, s.dq, fx.setup.q_initial);
    backend.write(cmd);
    ASSERT_EQ(backend.wait_next_cycle(), BackendStatus::kOk);
    backend.read(s);
    if (i > 50) {
      const double e = s.tau(1, index) - backend.applied_torque()(1, index);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 0.003);
  EXPECT_GT(sd, 0.8 * kTorqueSensorNoise);
  EXPECT_LT(sd, 1.2 * kTorqueSensorNoise);
  EXPECT_FALSE(scene.finger_contacts()[static_cast<std::size_t>(index)].touching);
  // then the index presses with 0.25 Nm on its base flexion: once it rests on the block, the
  // contact load balances the actuator (less the gravity load of a nearly hanging finger)
  double contact_avg = 0.0;
  double speed_avg = 0.0;  // the finger rests: its mean speed is small [rad/s]
  int m = 0;
  for (int i = 0; i < 800; ++i) {
    backend.read(s);
    cmd.tau = pd(s.q, s.dq, fx.setup.q_initial);
    cmd.tau(1, index) = 0.25;
    backend.write(cmd);
    backend.wait_next_cycle();
    backend.read(s);
    if (i >= 600) {
      contact_avg += s.tau(1, index) - backend.applied_torque()(1, index);
      speed_avg += std::abs(s.dq(1, index));
      ++m;
    }
  }
  contact_avg /= m;
  speed_avg /= m;
  EXPECT_TRUE(scene.finger_contacts()[static_cast<std::size_t>(index)].touching);
  EXPECT_GT(scene.finger_contacts()[static_cast<std::size_t>(index)].normal_force, 0.5);
  EXPECT_NEAR(contact_avg, -0.25, 0.05);
  EXPECT_LT(speed_avg, 0.5);  // the tip creeps along the block, it does not swing
}

// runs one pressing scene for a while and returns its final joint state and object pose
std::pair<FingerMatrix, Eigen::Matrix4d> run_press(std::uint64_t seed) {
  PressFixture fx;
  fx.block.mass = 0.05;  // light enough to be pushed around
  OdeScene scene(fx.setup);
  SimBackend backend(scene, 0.001, SensorParams{kTorqueSensorNoise, seed});
  HandState s;
  TorqueCommand cmd;
  cmd.finger_count = default_hand_model().finger_count();
  for (int i = 0; i < 600; ++i) {
    backend.read(s);
    cmd.tau = pd(s.q, s.dq, posture(0.0, 0.9, 0.8), 2.0, 0.02);
    // the sensor readings feed back into the command, so noise changes the path
    cmd.tau += 0.5 * (s.tau - backend.applied_torque());
    backend.write(cmd);
    backend.wait_next_cycle();
  }
  backend.read(s);
  return {s.q, scene.object_pose().matrix()};
}

TEST(SimBackend, SameInputsReplayExactlyAlsoInThreads) {
  const auto a = run_press(3);
  const auto b = run_press(3);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  const auto c = run_press(4);
  EXPECT_NE(a.first, c.first);
  std::pair<FingerMatrix, Eigen::Matrix4d> t1, t2;
  std::thread th1([&] { t1 = run_press(3); });
  std::thread th2([&] { t2 = run_press(3); });
  th1.join();
  th2.join();
  EXPECT_EQ(t1.first, a.first);
  EXPECT_EQ(t2.first, a.first);
  EXPECT_EQ(t1.second, a.second);
  EXPECT_EQ(t2.second, a.second);
}

TEST(SimBackend, BlowUpIsAFaultNotACrash) {
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = palm_down(0.3);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  OdeScene scene(setup);
  FingerMatrix tau = FingerMatrix::Zero();
  tau(1, 0) = std::nan("");
  EXPECT_EQ(scene.step(tau), PhysicsStatus::kBlowUp);
  EXPECT_TRUE(scene.blown_up());
  EXPECT_EQ(scene.step(FingerMatrix::Zero()), PhysicsStatus::kBlowUp);
  // through the backend: a body that runs away
  PhysicsParams strict;
  strict.max_speed = 1e-3;  // a finger falling under gravity exceeds this within a few steps
  OdeScene scene2(setup, strict);
  SimBackend backend(scene2);
  TorqueCommand cmd;
  cmd.finger_count = default_hand_model().finger_count();
  BackendStatus st = BackendStatus::kOk;
  for (int i = 0; i < 100 && st == BackendStatus::kOk; ++i) {
    backend.write(cmd);
    st = backend.wait_next_cycle();
  }
  EXPECT_EQ(st, BackendStatus::kFault);
  EXPECT_EQ(backend.fault().code, FaultCode::kNumerical);
  HandState s;
  EXPECT_EQ(backend.read(s), BackendStatus::kFault);
  EXPECT_EQ(backend.write(cmd), BackendStatus::kFault);
}

TEST(SimBackend, CountsTheOdeMessagesOfItsOwnStepsOnWhicheverThreadSteps) {
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = palm_down(0.3);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  OdeScene scene(setup);  // ODE is ready on this thread from here on
  SimBackend backend(scene);
  // a message on the thread that built the backend is not one of its steps'
  const int here_before = ode_messages_on_this_thread();
  dMessage(d_ERR_LCP, "a message of another world on this thread");
  EXPECT_EQ(ode_messages_on_this_thread(), here_before + 1);
  EXPECT_EQ(backend.solver_messages(), 0);
  // another thread steps it (as a hand emulator does) and raises messages of its own between
  // the cycles: the backend counts only what its steps raised there
  constexpr int kCycles = 60;
  int stepper_total = 0;
  std::thread stepper([&] {
    ensure_ode_thread();
    const int before = ode_messages_on_this_thread();
    TorqueCommand cmd;
    cmd.finger_count = default_hand_model().finger_count();
    for (int i = 0; i < kCycles; ++i) {
      cmd.tau.row(1).setConstant(0.3);
      backend.write(cmd);
      backend.wait_next_cycle();
      dMessage(d_ERR_LCP, "a message between two cycles");
    }
    stepper_total = ode_messages_on_this_thread() - before;
  });
  stepper.join();
  EXPECT_EQ(stepper_total - kCycles, backend.solver_messages());
  EXPECT_GE(backend.solver_messages(), 0);
  EXPECT_EQ(ode_messages_on_this_thread(), here_before + 1);
}

TEST(SimBackend, CommandsAreClampedAndStopStops) {
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = palm_down(0.3);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  OdeScene scene(setup);
  SimBackend backend(scene);
  EXPECT_EQ(backend.steps_per_cycle(), 2);
  EXPECT_DOUBLE_EQ(backend.cycle_period(), 0.001);
  TorqueCommand cmd;
  cmd.finger_count = default_hand_model().finger_count();
  cmd.tau(1, 0) = 50.0;
  EXPECT_EQ(backend.write(cmd), BackendStatus::kOk);
  EXPECT_DOUBLE_EQ(backend.applied_torque()(1, 0),
                   default_hand_model().finger(0).joints[1].max_torque);
  EXPECT_EQ(backend.clamped_commands(), 1);
  cmd.enabled = false;
  backend.write(cmd);
  EXPECT_EQ(backend.applied_torque().cwiseAbs().maxCoeff(), 0.0);
  backend.stop();
  HandState s;
  EXPECT_EQ(backend.read(s), BackendStatus::kStopped);
  EXPECT_EQ(backend.wait_next_cycle(), BackendStatus::kStopped);
}

TEST(Scene, MisuseIsRefused) {
  SceneSetup setup;
  EXPECT_THROW(OdeScene{setup}, ConfigError);  // no hand
  setup.hand = &default_hand_model();
  setup.q_initial = posture(0.0, 2.0, 0.3);  // beyond the base flexion limit
  EXPECT_THROW(OdeScene{setup}, ConfigError);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  setup.fingers = {7};
  EXPECT_THROW(OdeScene{setup}, ConfigError);
  setup.fingers = {};
  PhysicsParams p;
  p.step = 0.01;
  EXPECT_THROW(OdeScene(setup, p), ConfigError);
  OdeScene scene(setup);
  EXPECT_THROW(SimBackend(scene, 0.00075), ConfigError);
  EXPECT_THROW(SimBackend(scene, 0.001, SensorParams{-1.0, 1}), ConfigError);
}

TEST(Scene, SnapshotHasEveryShape) {
  SceneSetup setup;
  setup.hand = &default_hand_model();
  setup.world_T_palm = palm_down(0.3);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  setup.object = &ObjectCatalogue::default_catalogue().get("mug");
  OdeScene scene(setup);
  const SceneSnapshot snap = scene.snapshot();
  // table, palm, 5 x (3 capsules + 1 tip sphere), mug body and handle
  EXPECT_EQ(snap.shapes.size(), 1U + 1U + 20U + 2U);
  int objects = 0;
  for (const ShapeSnapshot& s : snap.shapes) {
    if (s.body == "object") ++objects;
    EXPECT_TRUE(s.world_T_shape.matrix().allFinite());
    EXPECT_GT(s.size.minCoeff(), 0.0) << s.body;
  }
  EXPECT_EQ(objects, 2);
  const int index = default_hand_model().finger_index("index");
  bool tip_found = false;
  for (const ShapeSnapshot& s : snap.shapes) {
    if (s.body != "index.tip") continue;
    tip_found = true;
    EXPECT_EQ(s.shape, Shape::kSphere);
    EXPECT_LT((s.world_T_shape.translation() - scene.fingertip(index)).norm(), 1e-9);
  }
  EXPECT_TRUE(tip_found);
}

}  // namespace
}  // namespace graspctl::sim
