// The grasp controller in closed loop with the hand model's own dynamics (tests/controller/
// model_sim.hpp): the open posture is held, the fingers close along their trajectories, the
// adaptive strategy stops a touched finger compliantly and draws the others around the object
// where it really is, the non-adaptive strategy drives through the contact, free motion never
// shows a contact, and no NaN ever leaves a step.
#include "controller/grasp_controller.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "controller/errors.hpp"
#include "controller/kinematics.hpp"
#include "protocol/data_files.hpp"
#include "tests/controller/model_sim.hpp"
#include "tests/controller/property.hpp"

namespace graspctl {
namespace {

using testing::ModelSim;
using testing::property_cases;

GraspPlan glue_stick_plan(int form = 2) {
  return plan_grasp(default_hand_model(), form, Approach::kTop, ExpectedObject{0.015, 0.11, 0.02});
}

// runs the loop: controller and model, closing after start_after cycles
struct Loop {
  GraspController controller;
  ModelSim sim;
  TorqueCommand cmd;
  Eigen::Vector2d object_start = Eigen::Vector2d::Zero();
  double displacement_at_grasp = std::numeric_limits<double>::quiet_NaN();

  Loop(const GraspPlan& plan, Strategy s, const ControllerParams& p, std::uint64_t seed)
      : controller(default_hand_model(), plan, s, p), sim(default_hand_model(), seed) {
    sim.coriolis = false;
    sim.substeps = 5;
    sim.state.q = plan.open_posture();
    sim.measure();
    controller.step(sim.state, cmd);
  }
  void place(const GraspPlan& plan, double dx, double dy) {
    sim.place_object(plan, Eigen::Vector2d(dx, dy));
    object_start = sim.centre;
  }
  void run(int cycles, int start_closing_at = 0) {
    for (int i = 0; i < cycles; ++i) {
      if (i == start_closing_at) controller.start_closing(sim.state.time);
      sim.advance(cmd);
      sim.measure();
      const StepStatus st = controller.step(sim.state, cmd);
      ASSERT_NE(st, StepStatus::kBadMeasurement);
      ASSERT_TRUE(cmd.tau.allFinite());
      if (std::isnan(displacement_at_grasp) && controller.phase() == GraspPhase::kGrasped)
        displacement_at_grasp = (sim.centre - object_start).norm();
    }
  }
  double tip_error(int f) const {
    const Eigen::Vector3d tip = fingertip_position(default_hand_model(), f, sim.state.q.col(f));
    return (tip - controller.diagnostics().fingers[static_cast<std::size_t>(f)].tip_desired).norm();
  }
};

TEST(GraspController, HoldsTheOpenPostureUntilToldToClose) {
  const GraspPlan plan = glue_stick_plan();
  Loop loop(plan, Strategy::kAdaptive, ControllerParams{}, 1);
  // disturb the fingers: the joint impedance brings them back
  loop.sim.state.q.col(0) += Eigen::Vector3d(0.05, 0.1, 0.1);
  loop.run(1500, 1 << 30);
  EXPECT_EQ(loop.controller.phase(), GraspPhase::kOpen);
  for (int f = 0; f < default_hand_model().finger_count(); ++f)
    EXPECT_LT((loop.sim.state.q.col(f) - plan.fingers[static_cast<std::size_t>(f)].q_open).norm(),
              0.01)
        << f;
  EXPECT_EQ(loop.controller.diagnostics().contacts, 0);
}

TEST(GraspController, ClosesAlongThePlannedTrajectoriesAndGraspsTheExpectedObject) {
  const GraspPlan plan = glue_stick_plan();
  for (Strategy s : {Strategy::kAdaptive, Strategy::kNonAdaptive}) {
    Loop loop(plan, s, ControllerParams{}, 2);
    loop.place(plan, 0.0, 0.0);
    // halfway: every fingertip follows its desired point closely, on the straight line
    loop.run(400);
    for (int k = 0; k < plan.form_size; ++k) {
      const int f = plan.form[static_cast<std::size_t>(k)];
      EXPECT_LT(loop.tip_error(f), 0.003) << to_string(s) << " finger " << f;
      const FingerPlan& fp = plan.fingers[static_cast<std::size_t>(f)];
      const Eigen::Vector3d tip =
          fingertip_position(default_hand_model(), f, loop.sim.state.q.col(f));
      const Eigen::Vector3d off = tip - fp.open_point;
      EXPECT_LT((off - off.dot(fp.closing_direction) * fp.closing_direction).norm(), 0.003);
      EXPECT_GT(off.dot(fp.closing_direction), 0.01);
    }
    loop.run(1600);
    EXPECT_EQ(loop.controller.phase(), GraspPhase::kGrasped) << to_string(s);
    EXPECT_EQ(loop.controller.diagnostics().contacts, 2);
    // the object at its expected place is hardly moved by either strategy
    EXPECT_LT(loop.displacement_at_grasp, 0.003) << to_string(s);
  }
}

// the adaptive strategy's rule: the first finger to touch stops compliantly (q_d = q(t_c),
// k_p = 0) and the springs draw the other finger onto the object where it really is
TEST(GraspController, AdaptiveStopsTheTouchedFingerAndDrawsTheOthersToTheObject) {
  const GraspPlan plan = glue_stick_plan();
  const int thumb = default_hand_model().thumb();
  const int index = default_hand_model().finger_index("index");
  Loop loop(plan, Strategy::kAdaptive, ControllerParams{}, 3);
  // the object sits 25 mm towards the thumb: the thumb touches first
  loop.place(plan, -0.025, 0.0);
  bool saw_drawn = false;
  double fastest_drawn = 0.0;
  Eigen::Vector3d q_tc = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2500 && loop.controller.phase() != GraspPhase::kGrasped; ++i) {
    loop.run(1, i == 0 ? 0 : -1);
    const Diagnostics& d = loop.controller.diagnostics();
    if (d.fingers[static_cast<std::size_t>(thumb)].in_contact) {
      ASSERT_EQ(d.fingers[static_cast<std::size_t>(index)].in_contact ? FingerMode::kGrasp
                                                                      : FingerMode::kCompliant,
                d.fingers[static_cast<std::size_t>(thumb)].mode);
      if (d.fingers[static_cast<std::size_t>(index)].mode == FingerMode::kDrawn) {
        // the compliant thumb keeps q(t_c) as its desired posture while the spring drives the
        // free index
        ASSERT_TRUE(d.springs[0].driven);
        if (!saw_drawn) q_tc = d.fingers[static_cast<std::size_t>(thumb)].q_desired;
        ASSERT_EQ(d.fingers[static_cast<std::size_t>(thumb)].q_desired, q_tc);
        saw_drawn = true;
        const Eigen::Vector3d v =
            fingertip_jacobian(default_hand_model(), index, loop.sim.state.q.col(index)) *
            loop.sim.state.dq.col(index);
        fastest_drawn = std::max(fastest_drawn, v.norm());
      }
    } else {
      ASSERT_FALSE(d.fingers[static_cast<std::size_t>(index)].in_contact);
    }
  }
  const Diagnostics& d = loop.controller.diagnostics();
  ASSERT_EQ(loop.controller.phase(), GraspPhase::kGrasped);
  EXPECT_TRUE(saw_drawn);
  // the shrinking rest length keeps the drawn finger near drawing_speed (0.1 m/s): the spring
  // lags the moving rest length and overshoots it a little
  EXPECT_LT(fastest_drawn, 0.15);
  EXPECT_GT(fastest_drawn, 0.05);
  EXPECT_LT(d.fingers[static_cast<std::size_t>(thumb)].contact_time,
            d.fingers[static_cast<std::size_t>(index)].contact_time);
  // the unplanned motion of the object is small: the thumb yielded instead of pushing
  EXPECT_LT(loop.displacement_at_grasp, 0.004);
  // the index met the object where it really is, 25 mm short of its planned point
  const Eigen::Vector3d tip =
      fingertip_position(default_hand_model(), index, loop.sim.state.q.col(index));
  EXPECT_NEAR((tip.head<2>() - loop.sim.centre).norm(), 0.015 + 0.009, 0.004);
  EXPECT_GT((tip - plan.fingers[static_cast<std::size_t>(index)].grasp_point).norm(), 0.015);
  // once grasped, the rest lengths ramp down by preload plus squeeze
  loop.run(600, -1);
  const ControllerParams p;
  EXPECT_NEAR(loop.controller.diagnostics().rest_offset, p.contact_preload + p.squeeze, 1e-12);
  EXPECT_NEAR(loop.controller.diagnostics().springs[0].rest_length,
              plan.rest_lengths[0] - p.contact_preload - p.squeeze, 1e-12);
}

// the squeeze ramp holds while a joint of the form is asked more than squeeze_torque_share of its
// limit: with a share the full squeeze would exceed, the rest lengths stop short of it, never
// grow back, and stop only once the demand has reached the share
TEST(GraspController, TheSqueezeHoldsAtTheJointsTorqueShare) {
  const GraspPlan plan = glue_stick_plan();
  ControllerParams p;
  p.squeeze_torque_share = 0.25;
  Loop loop(plan, Strategy::kAdaptive, p, 3);
  loop.place(plan, -0.025, 0.0);
  loop.run(2500);
  ASSERT_EQ(loop.controller.phase(), GraspPhase::kGrasped);
  double offset = loop.controller.diagnostics().rest_offset;
  for (int i = 0; i < 600; ++i) {
    loop.run(1, -1);
    const double now = loop.controller.diagnostics().rest_offset;
    ASSERT_GE(now, offset - 1e-15) << "the squeeze let go at cycle " << i;
    offset = now;
  }
  EXPECT_GT(offset, p.contact_preload);
  EXPECT_LT(offset, p.contact_preload + p.squeeze - 1e-3);
  double share = 0.0;
  for (int k = 0; k < plan.form_size; ++k) {
    const int f = plan.form[static_cast<std::size_t>(k)];
    const FingerModel& finger = default_hand_model().fingers()[static_cast<std::size_t>(f)];
    for (int j = 0; j < kDofPerFinger; ++j)
      share = std::max(
          share,
          std::abs(loop.controller.diagnostics().fingers[static_cast<std::size_t>(f)].command(j)) /
              finger.joints[static_cast<std::size_t>(j)].max_torque);
  }
  EXPECT_GT(share, 0.9 * p.squeeze_torque_share);
}

// with drawing_speed = 0 the rest lengths take their targets at the first contact (the paper's
// literal law), and the drawn finger moves much faster
TEST(GraspController, WithoutDrawingSpeedTheRestLengthsJumpToTheirTargets) {
  const GraspPlan plan = glue_stick_plan();
  const int index = default_hand_model().finger_index("index");
  ControllerParams p;
  p.drawing_speed = 0.0;
  Loop loop(plan, Strategy::kAdaptive, p, 3);
  loop.place(plan, -0.025, 0.0);
  double fastest = 0.0;
  bool drawn = false;
  loop.run(1);
  for (int i = 0; i < 2500 && loop.controller.phase() != GraspPhase::kGrasped; ++i) {
    loop.run(1, -1);
    const Diagnostics& d = loop.controller.diagnostics();
    if (d.fingers[static_cast<std::size_t>(index)].mode != FingerMode::kDrawn) continue;
    drawn = true;
    ASSERT_NEAR(d.springs[0].rest_length, plan.rest_lengths[0] - p.contact_preload, 1e-12);
    const Eigen::Vector3d v =
        fingertip_jacobian(default_hand_model(), index, loop.sim.state.q.col(index)) *
        loop.sim.state.dq.col(index);
    fastest = std::max(fastest, v.norm());
  }
  EXPECT_TRUE(drawn);
  EXPECT_EQ(loop.controller.phase(), GraspPhase::kGrasped);
  EXPECT_GT(fastest, 0.3);
}

// the baseline: whatever it touches, every finger keeps driving to its planned point
TEST(GraspController, NonAdaptiveKeepsDrivingToItsPlannedPointsThroughAContact) {
  const GraspPlan plan = glue_stick_plan();
  const int thumb = default_hand_model().thumb();
  for (double offset : {-0.025, 0.025}) {
    Loop loop(plan, Strategy::kNonAdaptive, ControllerParams{}, 4);
    loop.place(plan, offset, 0.0);
    loop.run(2500);
    const Diagnostics& d = loop.controller.diagnostics();
    ASSERT_EQ(loop.controller.phase(), GraspPhase::kGrasped);
    // the first finger touched long before the end and still never went compliant
    const int first = offset < 0 ? thumb : default_hand_model().finger_index("index");
    EXPECT_LT(d.fingers[static_cast<std::size_t>(first)].contact_time, 0.5);
    for (int k = 0; k < plan.form_size; ++k) {
      const int f = plan.form[static_cast<std::size_t>(k)];
      EXPECT_EQ(d.fingers[static_cast<std::size_t>(f)].mode, FingerMode::kGrasp);
      // both fingertips ended near their planned grasp points, having pushed the object there
      const Eigen::Vector3d tip =
          fingertip_position(default_hand_model(), f, loop.sim.state.q.col(f));
      EXPECT_LT((tip - plan.fingers[static_cast<std::size_t>(f)].grasp_point).norm(), 0.004) << f;
    }
    // the object was pushed back to the expected place: the unplanned motion of the paper
    EXPECT_GT((loop.sim.centre - loop.object_start).norm(), 0.02);
  }
}

// five fingers round the 50 mm bottle are planned closer than l_safe (30 mm) to their
// neighbours: the collision springs (eq. 15-17) must stay slack along the planned motion, or one
// pushes the index off its line while the impedance holds it, and throws it round the bottle
// when the first contact releases the impedance (the index then never touched the bottle)
TEST(GraspController, CollisionSpringsAreSlackAlongThePlannedTrajectoriesOfFiveFingers) {
  const GraspPlan plan =
      plan_grasp(default_hand_model(), 5, Approach::kTop, ExpectedObject{0.025, 0.20, 0.13});
  const int index = default_hand_model().finger_index("index");
  const int middle = default_hand_model().finger_index("middle");
  // the plan does fan index and middle closer than l_safe: the case this test is about
  ASSERT_LT((plan.fingers[static_cast<std::size_t>(index)].grasp_point -
             plan.fingers[static_cast<std::size_t>(middle)].grasp_point)
                .norm(),
            ControllerParams{}.safe_distance);
  Loop loop(plan, Strategy::kAdaptive, ControllerParams{}, 5);
  double worst_off_line = 0.0;
  for (int i = 0; i < 1200 && loop.controller.diagnostics().contacts == 0; ++i) {
    loop.run(1, i == 0 ? 0 : -1);
    const Diagnostics& d = loop.controller.diagnostics();
    for (int k = 0; k < d.spring_count; ++k) {
      const SpringReading& r = d.springs[static_cast<std::size_t>(k)];
      if (loop.controller.springs().spring(k).kind != SpringKind::kCollision) continue;
      // at most the tracking error's worth (before: 1.4 to 2 N on the index throughout)
      ASSERT_LT(std::abs(r.force), 0.05) << "collision spring " << k << " at cycle " << i;
    }
    const FingerPlan& fp = plan.fingers[static_cast<std::size_t>(index)];
    const Eigen::Vector3d off =
        fingertip_position(default_hand_model(), index, loop.sim.state.q.col(index)) -
        fp.open_point;
    worst_off_line = std::max(worst_off_line,
                              (off - off.dot(fp.closing_direction) * fp.closing_direction).norm());
  }
  EXPECT_LT(worst_off_line, 0.003);
  // with the bottle where it was expected, every finger reaches it and the grasp closes
  Loop grasp(plan, Strategy::kAdaptive, ControllerParams{}, 6);
  grasp.place(plan, 0.0, 0.0);
  grasp.sim.mass = 0.25;
  grasp.run(2500);
  EXPECT_EQ(grasp.controller.phase(), GraspPhase::kGrasped);
  EXPECT_EQ(grasp.controller.diagnostics().contacts, 5);
}

// property: free motion (no object) never declares a contact, over 100,000 noisy cycles
TEST(GraspController, NoFalseContactInFreeMotion) {
  const GraspPlan plan = glue_stick_plan(3);
  const int cycles = std::max(100000, property_cases(100000));
  const int episode = 2500;
  int done = 0;
  for (int e = 0; done < cycles; ++e) {
    Loop loop(plan, e % 2 == 0 ? Strategy::kAdaptive : Strategy::kNonAdaptive, ControllerParams{},
              100 + static_cast<std::uint64_t>(e));
    loop.sim.substeps = 1;
    for (int i = 0; i < episode; ++i) {
      if (i == 100) loop.controller.start_closing(loop.sim.state.time);
      if (i == 2000) loop.controller.release(loop.sim.state.time);
      loop.sim.advance(loop.cmd);
      loop.sim.measure();
      loop.controller.step(loop.sim.state, loop.cmd);
      ASSERT_EQ(loop.controller.detector().contact_count(), 0)
          << "false contact in episode " << e << " at cycle " << i;
    }
    EXPECT_EQ(loop.controller.phase(), GraspPhase::kReleased);
    done += episode;
  }
}

TEST(GraspController, ReleaseReturnsEveryFingerToItsOpenPosture) {
  const GraspPlan plan = glue_stick_plan();
  Loop loop(plan, Strategy::kAdaptive, ControllerParams{}, 5);
  loop.place(plan, 0.0, 0.0);
  loop.run(1500);
  ASSERT_EQ(loop.controller.phase(), GraspPhase::kGrasped);
  loop.sim.has_object = false;
  loop.controller.release(loop.sim.state.time);
  loop.run(1500, -1);
  EXPECT_EQ(loop.controller.phase(), GraspPhase::kReleased);
  for (int f = 0; f < default_hand_model().finger_count(); ++f)
    EXPECT_LT((loop.sim.state.q.col(f) - plan.fingers[static_cast<std::size_t>(f)].q_open).norm(),
              0.02);
}

TEST(GraspController, GravityIsCompensatedInAnyPalmOrientation) {
  const GraspPlan plan = glue_stick_plan();
  GraspController c(default_hand_model(), plan, Strategy::kAdaptive, ControllerParams{});
  HandState s;
  s.finger_count = default_hand_model().finger_count();
  s.q = plan.open_posture();
  TorqueCommand cmd;
  c.step(s, cmd);
  const FingerMatrix without = cmd.tau;
  const Eigen::Vector3d g(0.0, kStandardGravity, 0.0);
  c.set_gravity(g);
  c.step(s, cmd);
  for (int f = 0; f < default_hand_model().finger_count(); ++f) {
    const Eigen::Vector3d expected =
        gravity_torque(default_hand_model().finger(f), s.q.col(f), g) + without.col(f);
    EXPECT_LT((cmd.tau.col(f) - expected).norm(), 1e-12) << f;
  }
}

// property: no NaN leaves a step, whatever comes in
TEST(GraspController, NoNaNLeavesAStep) {
  const GraspPlan plan = glue_stick_plan(3);
  GraspController c(default_hand_model(), plan, Strategy::kAdaptive, ControllerParams{});
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> wild(-50.0, 50.0);
  std::uniform_int_distribution<int> pick(0, 9);
  TorqueCommand cmd;
  int bad = 0;
  for (int i = 0; i < property_cases(20000); ++i) {
    if (i == 100) c.start_closing(i * 1e-3);
    HandState s;
    s.finger_count = default_hand_model().finger_count();
    s.time = i * 1e-3;
    for (int f = 0; f < kMaxFingers; ++f) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        s.q(j, f) = wild(rng);
        s.dq(j, f) = wild(rng) * 10;
        s.tau(j, f) = wild(rng);
      }
    }
    // now and then a non-finite value, a singular posture or a wrong finger count
    switch (pick(rng)) {
      case 0:
        s.q(1, 2) = std::numeric_limits<double>::quiet_NaN();
        break;
      case 1:
        s.dq(0, 0) = std::numeric_limits<double>::infinity();
        break;
      case 2:
        s.q.setZero();
        s.dq.setZero();
        break;
      case 3:
        s.finger_count = 3;
        break;
      default:
        break;
    }
    const StepStatus st = c.step(s, cmd);
    ASSERT_TRUE(cmd.tau.allFinite()) << "cycle " << i;
    ASSERT_EQ(cmd.finger_count, default_hand_model().finger_count());
    for (int f = 0; f < default_hand_model().finger_count(); ++f)
      for (int j = 0; j < kDofPerFinger; ++j)
        ASSERT_LE(std::abs(cmd.tau(j, f)),
                  default_hand_model().finger(f).joints[static_cast<std::size_t>(j)].max_torque);
    if (st == StepStatus::kBadMeasurement) {
      ++bad;
      ASSERT_EQ(cmd.tau.norm(), 0.0);
    }
    const Diagnostics& d = c.diagnostics();
    ASSERT_TRUE(std::isfinite(d.spring_energy) || st == StepStatus::kBadMeasurement);
  }
  EXPECT_GT(bad, 0);
}

TEST(GraspController, InvalidSetUpIsRefusedNamingTheParameter) {
  const GraspPlan plan = glue_stick_plan();
  ControllerParams p;
  p.grasp_stiffness = -1.0;
  try {
    GraspController c(default_hand_model(), plan, Strategy::kAdaptive, p);
    FAIL() << "accepted a negative stiffness";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("grasp_stiffness"), std::string::npos) << e.what();
  }
  ControllerParams q;
  q.contact_window = 0;
  try {
    GraspController c(default_hand_model(), plan, Strategy::kAdaptive, q);
    FAIL() << "accepted an empty window";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("contact_window"), std::string::npos) << e.what();
  }
  // a plan that does not belong to the model
  GraspPlan broken = plan;
  broken.form[1] = 2;
  EXPECT_THROW(
      GraspController(default_hand_model(), broken, Strategy::kAdaptive, ControllerParams{}),
      ConfigError);
  broken = plan;
  broken.finger_count = 4;
  EXPECT_THROW(
      GraspController(default_hand_model(), broken, Strategy::kAdaptive, ControllerParams{}),
      ConfigError);
  broken = plan;
  broken.fingers[0].q_open(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(
      GraspController(default_hand_model(), broken, Strategy::kAdaptive, ControllerParams{}),
      ConfigError);
}

}  // namespace
}  // namespace graspctl
