// The approach-clearance rule: the swept distance of the hand's parts from the widened object,
// and the plans that obey it (docs/controller.md, The grasp plan).
#include "controller/approach_clearance.hpp"

#include <gtest/gtest.h>

#include <random>

#include "controller/errors.hpp"
#include "controller/grasp_plan.hpp"
#include "protocol/data_files.hpp"
#include "tests/controller/property.hpp"

namespace graspctl {
namespace {

WidenedObject stick() {
  WidenedObject o;
  o.radius = 0.015;
  o.height = 0.11;
  o.error = Eigen::Vector2d(0.045, 0.010);
  return o;
}

HandPart point(const Eigen::Vector3d& p, double radius) {
  return {p, p, radius, 0, 0};
}

// Above the widened top the clearance is the height above it less the part's radius; beside
// the widened footprint, the horizontal distance; a part that came down onto the footprint
// enters it.
TEST(ApproachClearance, FromTheTopAPartClearsTheWidenedObjectByItsDistance) {
  const WidenedObject o = stick();
  EXPECT_NEAR(swept_clearance(point({0.0, 0.0, 0.13}, 0.009), o, Approach::kTop), 0.011, 1e-12);
  EXPECT_NEAR(swept_clearance(point({0.045 + 0.015 + 0.02, 0.0, 0.05}, 0.009), o, Approach::kTop),
              0.011, 1e-12);
  EXPECT_LT(swept_clearance(point({0.05, 0.0, 0.09}, 0.009), o, Approach::kTop), 0.0);
  // a capsule lying across the top: its lowest sample decides
  const HandPart bar{{-0.03, 0.0, 0.12}, {0.03, 0.0, 0.125}, 0.005, 1, 1};
  EXPECT_NEAR(swept_clearance(bar, o, Approach::kTop), 0.005, 1e-12);
}

// From the side the hand came along +y: a part behind the object (on the palm's side) clears
// it by its distance from the widened near face; a part beside it passed nothing on the way.
TEST(ApproachClearance, FromTheSideThePathBehindAPartCounts) {
  const WidenedObject o = stick();
  EXPECT_NEAR(swept_clearance(point({0.0, -0.05, 0.05}, 0.0), o, Approach::kSide), 0.025, 1e-12);
  // past the object: it swept through it
  EXPECT_LT(swept_clearance(point({0.0, 0.05, 0.05}, 0.0), o, Approach::kSide), 0.0 + 1e-12);
  EXPECT_NEAR(swept_clearance(point({0.0, 0.05, 0.05}, 0.0), o, Approach::kSide), 0.0, 1e-12);
  EXPECT_NEAR(swept_clearance(point({0.08, 0.05, 0.05}, 0.0), o, Approach::kSide), 0.02, 1e-12);
}

// The shipped hand's plans for the paper's objects obey the rule: nothing but the pads comes
// within the plan's clearance of the widened object, and no offset of the planned error is
// exposed.
TEST(ApproachClearance, ThePapersTopGraspsClearTheirObjects) {
  struct Case {
    int form = 2;
    ExpectedObject object;
  };
  for (const Case& c : {Case{2, {0.015, 0.11, 0.073}}, Case{3, {0.015, 0.11, 0.073}},
                        Case{5, {0.025, 0.20, 0.133}}}) {
    const GraspPlan p = plan_grasp(default_hand_model(), c.form, Approach::kTop, c.object);
    SCOPED_TRACE(c.form);
    EXPECT_TRUE(p.descent.clear);
    EXPECT_GE(p.descent.clearance, PlanParams{}.clearance - 1e-9);
    EXPECT_EQ(p.descent.exposed_cells, 0);
    EXPECT_GT(p.descent.cells, 0);
    EXPECT_NEAR(p.descent.error.x(), 0.060 - c.object.radius, 1e-12);
    // the rule chose the grasp height: at or above half the object's height, below its top
    EXPECT_GE(p.object.grasp_height, 0.5 * c.object.height - 1e-12);
    EXPECT_LT(p.object.grasp_height, c.object.height);
  }
}

// Property: on random upright objects, a top plan that reports itself clear leaves no offset of
// the planned error exposed, keeps every part but the pads clear of the widened object, and
// chose the lowest grasp height that allows it (1 mm lower, the same hand strikes the widened
// object), unless it is at the bottom of its range.
TEST(ApproachClearance, ARandomObjectsTopPlanIsClearAndAsLowAsTheRuleAllows) {
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> radius(0.01, 0.035);
  std::uniform_real_distribution<double> height(0.05, 0.25);
  int clear_plans = 0;
  const int cases = testing::property_cases(40);
  for (int i = 0; i < cases; ++i) {
    ExpectedObject o{radius(rng), height(rng), 0.0};
    o.grasp_height = 0.5 * o.height;
    const int form = std::array{2, 3, 5}[static_cast<std::size_t>(i % 3)];
    GraspPlan p;
    try {
      p = plan_grasp(default_hand_model(), form, Approach::kTop, o);
    } catch (const ConfigError&) {
      continue;  // too large for the opening, or out of the fingers' reach
    }
    SCOPED_TRACE(::testing::Message() << "form " << form << " r " << o.radius << " h " << o.height);
    if (!p.descent.clear) {
      // where the rule cannot hold, the plan grasps as high as it may and says what is exposed
      EXPECT_LT(p.descent.clearance, PlanParams{}.clearance);
      continue;
    }
    ++clear_plans;
    EXPECT_EQ(p.descent.exposed_cells, 0);
    const std::vector<HandPart> palm = hand_parts(default_hand_model(), p.open_posture());
    WidenedObject w{o.radius, o.height, false, p.descent.error};
    const auto at = [&](double lower) {
      std::vector<HandPart> parts = palm;
      Eigen::Isometry3d t = p.object_T_palm;
      t.translation().z() -= lower;
      for (HandPart& h : parts) {
        h.a = t * h.a;
        h.b = t * h.b;
      }
      return least_clearance(parts, w, Approach::kTop).clearance;
    };
    EXPECT_GE(at(0.0), PlanParams{}.clearance - 1e-6);
    if (p.object.grasp_height > 0.5 * o.height + 0.002) {
      EXPECT_LT(at(0.001), PlanParams{}.clearance);
    }
  }
  EXPECT_GT(clear_plans, cases / 3);
}

}  // namespace
}  // namespace graspctl
