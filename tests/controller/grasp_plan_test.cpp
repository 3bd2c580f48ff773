// The grasp plan: open postures 120 mm apart within the joint limits, grasp points on the expected
// object's surface, straight trajectories along the closing axis, rest lengths from the planned
// grasp, the palm's pose for both approaches, the top view, and refusal of impossible grasps.
#include "controller/grasp_plan.hpp"

#include <gtest/gtest.h>

#include <string>

#include "controller/errors.hpp"
#include "controller/kinematics.hpp"
#include "protocol/data_files.hpp"

namespace graspctl {
namespace {

// the glue stick (30 mm) and the spray bottle (50 mm) of the paper, grasped near the top from
// above and at mid-height from the side
ExpectedObject glue_stick(Approach a) {
  return {0.015, 0.11, a == Approach::kTop ? 0.02 : 0.06};
}
ExpectedObject bottle(Approach a) {
  return {0.025, 0.22, a == Approach::kTop ? 0.13 : 0.12};
}

struct Case {
  int form;
  Approach approach;
  ExpectedObject object;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (Approach a : {Approach::kTop, Approach::kSide}) {
    out.push_back({2, a, glue_stick(a)});
    out.push_back({3, a, glue_stick(a)});
    out.push_back({2, a, bottle(a)});
    out.push_back({3, a, bottle(a)});
    out.push_back({5, a, bottle(a)});
  }
  return out;
}

TEST(GraspPlan, OpenPostureIsTheOpenDistanceApartWithinTheLimits) {
  for (const Case& c : cases()) {
    const GraspPlan p = plan_grasp(default_hand_model(), c.form, c.approach, c.object);
    const int thumb = default_hand_model().thumb();
    ASSERT_EQ(p.form_size, c.form);
    for (int k = 0; k < p.form_size; ++k) {
      const int f = p.form[static_cast<std::size_t>(k)];
      const FingerPlan& fp = p.fingers[static_cast<std::size_t>(f)];
      ASSERT_TRUE(fp.in_form);
      const FingerModel& fm = default_hand_model().finger(f);
      // within the joint limits, and the open point is where the posture puts the fingertip
      EXPECT_LT((clamp_to_joint_limits(fm, fp.q_open) - fp.q_open).norm(), 1e-15);
      EXPECT_LT((clamp_to_joint_limits(fm, fp.q_grasp) - fp.q_grasp).norm(), 1e-15);
      EXPECT_LT((fingertip_position(fm, fp.q_open) - fp.open_point).norm(), 1e-6);
      EXPECT_LT((fingertip_position(fm, fp.q_grasp) - fp.grasp_point).norm(), 1e-5);
      if (f != thumb) {
        // the tip surfaces 120 mm apart along the closing direction
        const double centres =
            fp.open_point.x() - p.fingers[static_cast<std::size_t>(thumb)].open_point.x();
        EXPECT_NEAR(centres - fm.tip_radius - default_hand_model().finger(thumb).tip_radius,
                    default_hand_model().open_gap(), 1e-6)
            << fm.name;
      }
    }
    EXPECT_EQ(p.open_posture().col(thumb), p.fingers[static_cast<std::size_t>(thumb)].q_open);
  }
}

TEST(GraspPlan, GraspPointsLieOnTheExpectedSurfaceAlongStraightClosingLines) {
  for (const Case& c : cases()) {
    const GraspPlan p = plan_grasp(default_hand_model(), c.form, c.approach, c.object);
    for (int k = 0; k < p.form_size; ++k) {
      const int f = p.form[static_cast<std::size_t>(k)];
      const FingerPlan& fp = p.fingers[static_cast<std::size_t>(f)];
      const double reach = c.object.radius + default_hand_model().finger(f).tip_radius;
      // distance from the object's axis in the object frame: the fingertip sphere touches it
      const Eigen::Vector3d o = p.to_object(fp.grasp_point);
      EXPECT_NEAR(o.head<2>().norm(), reach, 1e-9) << default_hand_model().finger(f).name;
      EXPECT_GT(o.z(), 0.0);
      EXPECT_LT(o.z(), c.object.height);
      // the fingertip closes horizontally along the object frame's x axis
      const Eigen::Vector3d dir = p.object_T_palm.linear() * fp.closing_direction;
      EXPECT_NEAR(std::abs(dir.x()), 1.0, 1e-9);
      EXPECT_EQ(dir.x() > 0.0, f == default_hand_model().thumb());
      EXPECT_NEAR(fp.trajectory_length, (fp.grasp_point - fp.open_point).norm(), 1e-15);
      EXPECT_LT((p.trajectory_point(f, 1.0) - fp.grasp_point).norm(), 1e-15);
      EXPECT_LT((p.trajectory_point(f, 0.0) - fp.open_point).norm(), 1e-15);
      // every point of the straight line is reachable within the limits
      // (checked by the planner; here: the open point is outside the object)
      EXPECT_GT(p.to_object(fp.open_point).head<2>().norm(), reach + 0.004);
    }
    // rest lengths: the planned inter-finger distances, thumb to each finger
    for (int k = 1; k < p.form_size; ++k) {
      const int f = p.form[static_cast<std::size_t>(k)];
      EXPECT_NEAR(p.rest_lengths[static_cast<std::size_t>(k - 1)],
                  (p.fingers[static_cast<std::size_t>(default_hand_model().thumb())].grasp_point -
                   p.fingers[static_cast<std::size_t>(f)].grasp_point)
                      .norm(),
                  1e-15);
    }
  }
}

TEST(GraspPlan, PalmPoseFacesDownFromTheTopAndSidewaysFromTheSide) {
  const GraspPlan top =
      plan_grasp(default_hand_model(), 2, Approach::kTop, glue_stick(Approach::kTop));
  const Eigen::Matrix3d rt = top.object_T_palm.linear();
  EXPECT_LT((rt.col(2) + Eigen::Vector3d::UnitZ()).norm(), 1e-12);  // palm z points down
  EXPECT_LT((rt.col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);  // closing along x
  // the palm is above the object's top, and the planned axis point is at the grasp height
  EXPECT_GT(top.object_T_palm.translation().z(), glue_stick(Approach::kTop).height);
  const Eigen::Vector3d axis = top.to_object(top.palm_p_object);
  EXPECT_LT((axis - Eigen::Vector3d(0, 0, top.object.grasp_height)).norm(), 1e-12);

  const GraspPlan side =
      plan_grasp(default_hand_model(), 2, Approach::kSide, glue_stick(Approach::kSide));
  const Eigen::Matrix3d rs = side.object_T_palm.linear();
  EXPECT_NEAR(rs.col(2).z(), 0.0, 1e-12);  // the palm faces the object horizontally
  EXPECT_LT((rs.col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((rs * rs.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(rs.determinant(), 1.0, 1e-12);
  // the palm stands clear of the object's surface
  EXPECT_GT(std::abs(side.object_T_palm.translation().y()), glue_stick(Approach::kSide).radius);
}

// The thumb closes on the line through the middle of the form's other fingers, from the top and
// from the side, so that the grasp's forces make no couple about the object.
TEST(GraspPlan, TheThumbOpposesTheFingersMiddleInBothApproaches) {
  for (Approach a : {Approach::kTop, Approach::kSide}) {
    for (int form : {2, 3}) {
      const GraspPlan p = plan_grasp(default_hand_model(), form, a, glue_stick(a));
      double middle = 0.0;
      for (int k = 1; k < p.form_size; ++k)
        middle += p.fingers[static_cast<std::size_t>(p.form[static_cast<std::size_t>(k)])]
                      .grasp_point.y();
      middle /= p.form_size - 1;
      const FingerPlan& thumb = p.fingers[static_cast<std::size_t>(p.form[0])];
      EXPECT_NEAR(thumb.grasp_point.y(), middle, 1e-9) << to_string(a) << " form " << form;
      EXPECT_NEAR(thumb.open_point.y(), middle, 1e-6) << to_string(a) << " form " << form;
    }
  }
}

TEST(GraspPlan, TopViewShowsTheFootprintsAndTrajectoriesFromAbove) {
  const GraspPlan p =
      plan_grasp(default_hand_model(), 3, Approach::kTop, glue_stick(Approach::kTop));
  for (int f = 0; f < p.finger_count; ++f) {
    const TopViewFinger& v = p.top_view[static_cast<std::size_t>(f)];
    const FingerPlan& fp = p.fingers[static_cast<std::size_t>(f)];
    EXPECT_EQ(v.in_form, fp.in_form);
    EXPECT_LT((v.footprint - p.to_object(fp.open_point).head<2>()).norm(), 1e-15);
    EXPECT_LT((v.arrow_to - p.to_object(fp.grasp_point).head<2>()).norm(), 1e-15);
    EXPECT_EQ(v.footprint_radius, default_hand_model().finger(f).tip_radius);
    if (fp.in_form) {
      // open footprints are half the opening and a tip radius from the expected centre along x
      EXPECT_NEAR(std::abs(v.footprint.x()), default_hand_model().open_half_width(f), 1e-6);
    }
  }
  // fingers outside the form are parked, and do not move
  EXPECT_FALSE(p.fingers[3].in_form);
  EXPECT_EQ(p.fingers[3].open_point, p.fingers[3].grasp_point);
}

TEST(GraspPlan, ImpossibleGraspsAreRefusedWithAClearMessage) {
  auto message = [](int form, Approach a, ExpectedObject o) {
    try {
      plan_grasp(default_hand_model(), form, a, o);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(4, Approach::kTop, glue_stick(Approach::kTop)).find("form"), std::string::npos);
  EXPECT_NE(message(2, Approach::kTop, {0.0, 0.1, 0.05}).find("object radius"), std::string::npos);
  EXPECT_NE(message(2, Approach::kTop, {0.06, 0.1, 0.05}).find("object radius"), std::string::npos);
  EXPECT_NE(message(2, Approach::kTop, {0.015, -0.1, 0.05}).find("object height"),
            std::string::npos);
  EXPECT_NE(message(2, Approach::kTop, {0.015, 0.1, 0.2}).find("grasp_height"), std::string::npos);
  // from the side, a grasp this low puts the palm into the table
  EXPECT_NE(message(5, Approach::kSide, {0.025, 0.22, 0.02}).find("table"), std::string::npos);
}

}  // namespace
}  // namespace graspctl
