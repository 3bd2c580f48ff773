// The scene on MuJoCo: the hand is built where its model says, the palm follows its script,
// objects stand on the table, the joints keep their limits and the tendon its coupling, the
// torque sensors feel contacts and pushes with the right lever arms and signs, and the same
// inputs replay exactly, also in threads. Fingers are driven by a joint-space PD written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "controller/errors.hpp"
#include "protocol/data_files.hpp"
#include "sim/mujoco_scene.hpp"
#include "sim/object_catalogue.hpp"
#include "sim/sim_backend.hpp"
#include "tests/sim/scene_helpers.hpp"

namespace graspctl::sim {
namespace {

using test::hand_at;
using test::palm_down;
using test::pd;
using test::posture;
using test::tilt_of;

// finger f's joint anchors and axes as the scene's link poses place them (abduction, base
// flexion, medial, distal), computed here without the scene's own code
struct FingerAxes {
  std::array<Eigen::Vector3d, 4> anchor;
  std::array<Eigen::Vector3d, 4> axis;
};

FingerAxes axes_of(const Scene& scene, int f) {
  const FingerModel& fm = scene.hand().finger(f);
  FingerAxes a;
  for (int l = 0; l < kLinksPerFinger; ++l) {
    const LinkModel& lm = fm.links[static_cast<std::size_t>(l)];
    const Eigen::Isometry3d t = scene.link_pose(f, l);
    a.anchor[static_cast<std::size_t>(l) + 1] = t * Eigen::Vector3d(0, 0, -lm.com * lm.length);
    a.axis[static_cast<std::size_t>(l) + 1] = t.linear().col(1);
  }
  a.anchor[0] = a.anchor[1];
  a.axis[0] = (scene.palm_pose() * fm.palm_T_base).linear().col(0);
  return a;
}

// the torque of a force at a point on finger f's actuated joints, for a load on its distal link
// (the distal joint's share reaches the medial actuator through the coupling) [Nm]
Eigen::Vector3d distal_load_torque(const Scene& scene, int f, const Eigen::Vector3d& at,
                                   const Eigen::Vector3d& force) {
  const FingerAxes a = axes_of(scene, f);
  auto moment = [&](int j) {
    const auto i = static_cast<std::size_t>(j);
    return a.axis[i].dot((at - a.anchor[i]).cross(force));
  };
  return {moment(0), moment(1), moment(2) + scene.hand().finger(f).distal_coupling * moment(3)};
}

// gravity's torque on finger f's actuated joints [Nm]
Eigen::Vector3d gravity_torque(const Scene& scene, int f) {
  const FingerModel& fm = scene.hand().finger(f);
  const FingerAxes a = axes_of(scene, f);
  const Eigen::Vector3d g(0, 0, -scene.physics().gravity);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int l = 0; l < kLinksPerFinger; ++l) {
    const Eigen::Vector3d w = fm.links[static_cast<std::size_t>(l)].mass * g;
    const Eigen::Vector3d c = scene.link_pose(f, l).translation();
    auto moment = [&](int j) {
      const auto i = static_cast<std::size_t>(j);
      return a.axis[i].dot((c - a.anchor[i]).cross(w));
    };
    out(0) += moment(0);
    out(1) += moment(1);
    if (l >= 1) out(2) += moment(2);
    if (l >= 2) out(2) += fm.distal_coupling * moment(3);
  }
  return out;
}

TEST(MujocoScene, HandIsBuiltWhereItsModelSays) {
  std::mt19937_64 rng(42);
  const HandModel& hand = default_hand_model();
  for (int trial = 0; trial < 40; ++trial) {
    FingerMatrix q = FingerMatrix::Zero();
    for (int f = 0; f < hand.finger_count(); ++f) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        const JointLimits& lim = hand.finger(f).joints[static_cast<std::size_t>(j)];
        q(j, f) = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
      }
    }
    const SceneSetup setup = hand_at(palm_down(0.3 + 0.1 * trial / 40.0, 0.01 * trial), q);
    const MujocoScene scene(setup);
    EXPECT_EQ(scene.engine(), Engine::kMujoco);
    FingerMatrix q_read, dq_read;
    scene.joint_state(q_read, dq_read);
    EXPECT_LT((q_read - q).cwiseAbs().maxCoeff(), 1e-12) << trial;
    EXPECT_EQ(dq_read.cwiseAbs().maxCoeff(), 0.0);
    for (int f = 0; f < hand.finger_count(); ++f) {
      const auto frames = finger_frames(hand, f, setup.world_T_palm, q.col(f));
      for (int l = 0; l < kLinksPerFinger; ++l) {
        const LinkModel& lm = hand.finger(f).links[static_cast<std::size_t>(l)];
        const Eigen::Isometry3d want =
            frames[static_cast<std::size_t>(l)] * Eigen::Translation3d(0, 0, lm.com * lm.length);
        EXPECT_LT((scene.link_pose(f, l).matrix() - want.matrix()).cwiseAbs().maxCoeff(), 1e-9)
            << trial << " " << f << " " << l;
      }
      EXPECT_LT((scene.fingertip(f) - frames[3].translation()).norm(), 1e-9);
      EXPECT_LT(std::abs(scene.coupling_error(f)), 1e-12);
    }
    EXPECT_LT((scene.palm_pose().matrix() - setup.world_T_palm.matrix()).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

// the palm is a free body welded to the scripted mocap target: it follows the path within a
// micrometre (its weight sags the weld by about 1 nm), arrives and stays, and the fingers ride
TEST(MujocoScene, PalmFollowsTheScriptedPath) {
  const SceneSetup setup = hand_at(palm_down(0.3), posture(0.0, 0.3, 0.3));
  MujocoScene scene(setup);
  Eigen::Isometry3d target = palm_down(0.25, 0.02);
  target.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  constexpr int kSteps = 200;
  scene.move_palm_to(target, kSteps);
  const Eigen::AngleAxisd turn(target.linear() * setup.world_T_palm.linear().transpose());
  FingerMatrix q, dq;
  double worst_position = 0.0;
  double worst_rotation = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    scene.joint_state(q, dq);
    ASSERT_EQ(scene.step(pd(q, dq, setup.q_initial)), PhysicsStatus::kOk);
    // the script: constant velocity and angular velocity from the start to the target
    const double s = static_cast<double>(i) / kSteps;
    const Eigen::Vector3d p = setup.world_T_palm.translation() +
                              s * (target.translation() - setup.world_T_palm.translation());
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(s * turn.angle(), turn.axis()) * setup.world_T_palm.linear();
    worst_position = std::max(worst_position, (scene.palm_pose().translation() - p).norm());
    worst_rotation = std::max(worst_rotation, (scene.palm_pose().linear() - r).norm());
  }
  EXPECT_LT(worst_position, 1e-6);
  EXPECT_LT(worst_rotation, 1e-6);
  EXPECT_LT((scene.palm_pose().translation() - target.translation()).norm(), 1e-6);
  // every finger rode along (within the tendon's coupling error, a few 1e-8 rad here)
  scene.joint_state(q, dq);
  for (int f = 0; f < default_hand_model().finger_count(); ++f) {
    const auto frames = finger_frames(default_hand_model(), f, scene.palm_pose(), q.col(f));
    EXPECT_LT((scene.fingertip(f) - frames[3].translation()).norm(), 1e-6) << f;
  }
  for (int i = 0; i < 100; ++i) {
    scene.joint_state(q, dq);
    scene.step(pd(q, dq, setup.q_initial));
  }
  EXPECT_LT((scene.palm_pose().translation() - target.translation()).norm(), 1e-6);
  EXPECT_LT((scene.palm_pose().linear() - target.linear()).norm(), 1e-6);
}

// cylinders stand on MuJoCo's plane-cylinder collision (3 contacts), boxes on 4, spheres on 1,
// the lying banana's capsule on 2
TEST(MujocoScene, EveryCatalogueObjectStandsStillOnTheTable) {
  for (const ObjectModel& o : ObjectCatalogue::default_catalogue().objects()) {
    SceneSetup setup = hand_at(palm_down(0.6), posture(0.0, 0.3, 0.3));
    setup.object = &o;
    MujocoScene scene(setup);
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
    EXPECT_LT(scene.object_angular_velocity().norm(), 0.01) << o.id;
    EXPECT_EQ(scene.solver_messages(), 0) << o.id;
  }
}

TEST(MujocoScene, JointsRespectTheirLimitsAndTheTendonTheCoupling) {
  const int index = default_hand_model().finger_index("index");
  SceneSetup setup = hand_at(palm_down(0.3), posture(0.0, 0.3, 0.3));
  setup.fingers = {index};
  MujocoScene scene(setup);
  FingerMatrix q, dq;
  // full torque beyond every upper limit
  FingerMatrix tau = FingerMatrix::Zero();
  const FingerModel& fm = default_hand_model().finger(index);
  for (int j = 0; j < kDofPerFinger; ++j)
    tau(j, index) = fm.joints[static_cast<std::size_t>(j)].max_torque;
  double worst_coupling = 0.0;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(scene.step(tau), PhysicsStatus::kOk);
    worst_coupling = std::max(worst_coupling, std::abs(scene.coupling_error(index)));
  }
  scene.joint_state(q, dq);
  for (int j = 0; j < kDofPerFinger; ++j) {
    const JointLimits& lim = fm.joints[static_cast<std::size_t>(j)];
    EXPECT_LT(std::abs(q(j, index) - lim.upper), 1e-3) << j;
  }
  // the joint equality holds within the step: under a full medial torque the distal joint lags
  // by 7e-5 rad while it accelerates (measured), not at all once at the stop
  EXPECT_LT(worst_coupling, 1e-3);
  EXPECT_LT(std::abs(scene.coupling_error(index)), 1e-6);
  // a PD holds a posture, the distal joint follows the medial one
  const FingerMatrix target = posture(0.1, 0.5, 0.6);
  for (int i = 0; i < 2000; ++i) {
    scene.joint_state(q, dq);
    scene.step(pd(q, dq, target, 3.0, 0.03));
  }
  scene.joint_state(q, dq);
  EXPECT_LT((q.col(index) - target.col(index)).cwiseAbs().maxCoeff(), 0.03);
  EXPECT_LT(std::abs(scene.coupling_error(index)), 1e-4);
}

// a heavy block beside the index fingertip, on the thumb's side: flexing the index presses its
// fingertip against the block's +x face; the palm faces down, the index alone is mounted
struct PressFixture {
  ObjectModel block;
  SceneSetup setup;
  int index = default_hand_model().finger_index("index");
  PressFixture() {
    setup = hand_at(palm_down(0.2), posture(0.0, 0.3, 0.3));
    setup.fingers = {index};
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

// Once the fingertip rests on the block, the contact's load on each joint balances the actuator
// and gravity: the force MuJoCo reports in the contact frame acts on the finger with the sign
// and at the point the torque sensors assume. The contact's normal points into the block (-x).
TEST(MujocoScene, APressedFingertipsContactLoadBalancesItsActuator) {
  PressFixture fx;
  MujocoScene scene(fx.setup);
  const int index = fx.index;
  FingerMatrix q, dq;
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();
  double normal_force = 0.0;
  int n = 0;
  for (int i = 0; i < 3000; ++i) {
    scene.joint_state(q, dq);
    FingerMatrix tau = pd(q, dq, fx.setup.q_initial);
    tau(1, index) = 0.25;
    ASSERT_EQ(scene.step(tau), PhysicsStatus::kOk);
    if (i >= 2000) {
      residual += tau.col(index) + scene.contact_torque().col(index) + gravity_torque(scene, index);
      contact += scene.contact_torque().col(index);
      normal_force += scene.finger_contacts()[static_cast<std::size_t>(index)].normal_force;
      ++n;
    }
  }
  residual /= n;
  contact /= n;
  normal_force /= n;
  EXPECT_TRUE(scene.finger_contacts()[static_cast<std::size_t>(index)].touching);
  EXPECT_GT(normal_force, 0.5);
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 0.005) << residual.transpose();
  EXPECT_NEAR(contact(1), -0.25, 0.02);
  const std::vector<ObjectContact> contacts = scene.object_contacts();
  ASSERT_FALSE(contacts.empty());
  for (const ObjectContact& c : contacts) {
    EXPECT_EQ(c.finger, index);
    EXPECT_GT(-c.normal.x(), 0.99) << c.normal.transpose();
    EXPECT_NEAR(c.friction, std::sqrt(1.0 * 1.0), 1e-12);
    EXPECT_NEAR(c.torsion, 2.0 / 3.0 * c.friction * scene.physics().finger_patch_radius, 1e-12);
  }
  // the lever arm: the normal force at the contact point, against the block's face, makes
  // nearly all of the base flexion load (friction along the face adds the rest)
  const Eigen::Vector3d lever = distal_load_torque(scene, index, contacts.front().point,
                                                   -normal_force * contacts.front().normal);
  EXPECT_NEAR(lever(1), contact(1), 0.1 * std::abs(contact(1)));
}

// an operator's push on the fingertip is a force MuJoCo applies at the fingertip: the finger
// comes to rest where its PD balances the push and gravity, and the torque sensors read the
// push's moment about each joint
TEST(MujocoScene, AnExternalPushIsSeenByTheTorqueSensors) {
  PressFixture fx;
  SceneSetup setup = fx.setup;
  setup.object = nullptr;
  MujocoScene scene(setup);
  const int index = fx.index;
  const Eigen::Vector3d push(0.5, 0.2, -0.3);
  scene.set_external_force(index, push);
  FingerMatrix q, dq, tau;
  for (int i = 0; i < 4000; ++i) {
    scene.joint_state(q, dq);
    tau = pd(q, dq, setup.q_initial, 5.0, 0.05);
    ASSERT_EQ(scene.step(tau), PhysicsStatus::kOk);
  }
  scene.joint_state(q, dq);
  EXPECT_LT(dq.col(index).norm(), 1e-6);
  const Eigen::Vector3d sensed = scene.contact_torque().col(index);
  const Eigen::Vector3d expected = distal_load_torque(scene, index, scene.fingertip(index), push);
  EXPECT_GT(sensed.norm(), 0.03);
  EXPECT_LT((sensed - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((tau.col(index) + sensed + gravity_torque(scene, index)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(scene.contact_count(), 0);
  scene.set_external_force(index, Eigen::Vector3d::Zero());
  scene.step(tau);
  EXPECT_EQ(scene.contact_torque().cwiseAbs().maxCoeff(), 0.0);
}

// the palm lowered onto the stick's top touches it: its contacts are among the object's contacts
// (finger -1), their normals pointing down into the stick
TEST(MujocoScene, ThePalmsContactsWithTheObjectAreAmongItsContacts) {
  const ObjectModel& stick = ObjectCatalogue::default_catalogue().get("glue_stick");
  SceneSetup setup = hand_at(palm_down(0.3), posture(0.0, 0.3, 0.3));
  setup.fingers = {0, 1};
  setup.object = &stick;
  MujocoScene scene(setup);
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

// the lowest point of the hand from the drawn shapes (capsule ends, spheres, box corners) [m]
double lowest_drawn_point(const SceneSnapshot& snap) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const ShapeSnapshot& s : snap.shapes) {
    if (s.body == "table" || s.body == "object") continue;
    const Eigen::Isometry3d& t = s.world_T_shape;
    if (s.shape == Shape::kBox) {
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5);
        lowest = std::min(lowest, (t * corner.cwiseProduct(s.size)).z());
      }
    } else {
      const double half = s.shape == Shape::kCapsule ? 0.5 * s.size.z() : 0.0;
      for (double e : {-half, half})
        lowest = std::min(lowest, (t * Eigen::Vector3d(0, 0, e)).z() - s.size.x());
    }
  }
  return lowest;
}

// the contacts of the last step by the bodies they join; the hand's height above the object
TEST(MujocoScene, StepLoadCountsTheContactsAndHeightTheHandsLowestPoint) {
  const ObjectModel& stick = ObjectCatalogue::default_catalogue().get("glue_stick");
  SceneSetup setup = hand_at(palm_down(0.6), posture(0.0, 0.3, 0.3));
  setup.fingers = {0, 1, 2};
  setup.object = &stick;
  MujocoScene scene(setup);
  FingerMatrix q, dq;
  for (int i = 0; i < 50; ++i) {
    scene.joint_state(q, dq);
    ASSERT_EQ(scene.step(pd(q, dq, setup.q_initial)), PhysicsStatus::kOk);
  }
  const StepLoad& load = scene.step_load();
  EXPECT_EQ(load.fingers, 3);
  EXPECT_EQ(load.finger_object + load.finger_other + load.palm_object, 0);
  // a cylinder on the plane: MuJoCo's plane-cylinder collision gives 3 contacts
  EXPECT_EQ(load.object_table, 3);
  EXPECT_EQ(scene.contact_count(), load.object_table);
  // the weld (6), three tendons (1 each) and three rigid contacts (3 rows each, no stop engaged)
  EXPECT_EQ(scene.constraint_rows(), 6 + 3 + 3 * 3);
  EXPECT_GT(scene.height_above_object(), 0.3);
  EXPECT_NEAR(scene.height_above_object(),
              lowest_drawn_point(scene.snapshot()) - scene.object_com().z() - scene.object_bound(),
              1e-12);
  EXPECT_GT(scene.hand_clearance(Eigen::Vector3d::Zero()), 0.2);
  EXPECT_LT(scene.hand_clearance(Eigen::Vector3d(0, 0, -0.55)), 0.0);
  // straight fingers pressed onto the table: soft contacts of fingers with something else
  SceneSetup low = setup;
  low.world_T_palm = palm_down(0.08);
  low.q_initial = posture(0.0, 0.0, 0.0);
  MujocoScene pressed(low);
  for (int i = 0; i < 200 && pressed.step_load().finger_other == 0; ++i) {
    pressed.joint_state(q, dq);
    ASSERT_EQ(pressed.step(pd(q, dq, low.q_initial)), PhysicsStatus::kOk);
  }
  EXPECT_GT(pressed.step_load().finger_other, 0);
  EXPECT_EQ(pressed.step_load().finger_object, 0);
  EXPECT_LT(pressed.height_above_object(), 0.0);
  EXPECT_NEAR(
      pressed.height_above_object(),
      lowest_drawn_point(pressed.snapshot()) - pressed.object_com().z() - pressed.object_bound(),
      1e-12);
}

TEST(MujocoScene, SnapshotHasEveryShape) {
  SceneSetup setup = hand_at(palm_down(0.3), posture(0.0, 0.3, 0.3));
  setup.object = &ObjectCatalogue::default_catalogue().get("mug");
  const MujocoScene scene(setup);
  const SceneSnapshot snap = scene.snapshot();
  // table, palm, 5 x (3 capsules + 1 tip sphere), mug body and handle
  ASSERT_EQ(snap.shapes.size(), 1U + 1U + 20U + 2U);
  EXPECT_EQ(snap.shapes.front().body, "table");
  int objects = 0;
  for (const ShapeSnapshot& s : snap.shapes) {
    if (s.body == "object") ++objects;
    EXPECT_TRUE(s.world_T_shape.matrix().allFinite());
    EXPECT_GT(s.size.minCoeff(), 0.0) << s.body;
  }
  EXPECT_EQ(objects, 2);
  const int index = default_hand_model().finger_index("index");
  int found = 0;
  for (const ShapeSnapshot& s : snap.shapes) {
    if (s.body == "index.tip") {
      ++found;
      EXPECT_EQ(s.shape, Shape::kSphere);
      EXPECT_LT((s.world_T_shape.translation() - scene.fingertip(index)).norm(), 1e-12);
    }
    if (s.body == "index.medial") {
      ++found;
      EXPECT_EQ(s.shape, Shape::kCapsule);
      EXPECT_NEAR(s.size.z(), default_hand_model().finger(index).links[1].length, 1e-15);
      EXPECT_LT((s.world_T_shape.matrix() - scene.link_pose(index, 1).matrix()).norm(), 1e-12);
    }
  }
  EXPECT_EQ(found, 2);
}

// runs one pressing scene through the simulated hand and returns its final joint state and the
// object's pose
std::pair<FingerMatrix, Eigen::Matrix4d> run_press(std::uint64_t seed) {
  PressFixture fx;
  fx.block.mass = 0.05;  // light enough to be pushed around
  const std::unique_ptr<Scene> scene = make_scene(fx.setup, {}, Engine::kMujoco);
  SimBackend backend(*scene, 0.001, SensorParams{kTorqueSensorNoise, seed});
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
  return {s.q, scene->object_pose().matrix()};
}

TEST(MujocoScene, SameInputsReplayExactlyAlsoInThreads) {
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

TEST(MujocoScene, BlowUpIsAStatusNotACrash) {
  const SceneSetup setup = hand_at(palm_down(0.3), posture(0.0, 0.3, 0.3));
  MujocoScene scene(setup);
  FingerMatrix tau = FingerMatrix::Zero();
  tau(1, 0) = std::nan("");
  EXPECT_EQ(scene.step(tau), PhysicsStatus::kBlowUp);
  EXPECT_TRUE(scene.blown_up());
  EXPECT_EQ(scene.step(FingerMatrix::Zero()), PhysicsStatus::kBlowUp);
  // a push that is not a number never reaches MuJoCo either
  MujocoScene pushed(setup);
  pushed.set_external_force(0, Eigen::Vector3d(0, std::nan(""), 0));
  EXPECT_EQ(pushed.step(FingerMatrix::Zero()), PhysicsStatus::kBlowUp);
  // a body that runs away: a finger falling under gravity exceeds 1 mm/s within a few steps
  PhysicsParams strict;
  strict.max_speed = 1e-3;
  MujocoScene falling(setup, strict);
  PhysicsStatus st = PhysicsStatus::kOk;
  for (int i = 0; i < 100 && st == PhysicsStatus::kOk; ++i)
    st = falling.step(FingerMatrix::Zero());
  EXPECT_EQ(st, PhysicsStatus::kBlowUp);
  EXPECT_TRUE(falling.blown_up());
  // the same scene at the default limits does not blow up
  MujocoScene calm(setup);
  for (int i = 0; i < 100; ++i)
    ASSERT_EQ(calm.step(FingerMatrix::Zero()), PhysicsStatus::kOk);
}

TEST(MujocoScene, MisuseIsRefused) {
  SceneSetup setup;
  EXPECT_THROW(MujocoScene{setup}, ConfigError);            // no hand
  setup = hand_at(palm_down(0.3), posture(0.0, 2.0, 0.3));  // beyond the base flexion limit
  EXPECT_THROW(MujocoScene{setup}, ConfigError);
  setup.q_initial = posture(0.0, 0.3, 0.3);
  setup.fingers = {7};
  EXPECT_THROW(MujocoScene{setup}, ConfigError);
  setup.fingers = {};
  PhysicsParams p;
  p.step = 0.01;
  EXPECT_THROW(MujocoScene(setup, p), ConfigError);
  // what graspctl does not check, MuJoCo's compiler does: its message reaches the user
  ObjectModel massless = ObjectCatalogue::default_catalogue().get("glue_stick");
  massless.mass = 0.0;
  setup.object = &massless;
  try {
    MujocoScene scene(setup);
    ADD_FAILURE() << "a massless object was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspctl::sim
