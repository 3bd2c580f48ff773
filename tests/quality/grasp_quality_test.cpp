// The grasp quality on grasps whose answer is known: an antipodal pinch (no torque about its axis
// with point contacts), grasps from one side (never force-closure), a symmetric three-finger
// grasp and seeded random grasps of a sphere against an epsilon found by brute force over every
// plane through six wrenches; more friction or one more contact never lowers epsilon.
#include "quality/grasp_quality.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "controller/errors.hpp"
#include "tests/controller/property.hpp"

namespace graspctl::quality {
namespace {

using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// a contact on a sphere of radius r about the origin, at the direction d, pressing inwards
Contact on_sphere(const Eigen::Vector3d& d, double r, double friction) {
  Contact c;
  c.point = r * d.normalized();
  c.normal = -d.normalized();
  c.friction = friction;
  return c;
}

std::vector<Contact> three_on_the_equator(double friction) {
  std::vector<Contact> grasp;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 3.0;
    grasp.push_back(on_sphere({std::cos(a), std::sin(a), 0.0}, 0.03, friction));
  }
  return grasp;
}

// Epsilon by brute force, independent of Qhull: every hyperplane through six affinely independent
// wrenches that has all of them on one side holds a facet of their hull; epsilon is the origin's
// smallest distance from those planes, or 0 when the origin is not strictly inside all of them.
double brute_force_epsilon(const Wrenches& w) {
  const int n = static_cast<int>(w.cols());
  std::vector<int> pick{0, 1, 2, 3, 4, 5};
  double best = 1e300;
  while (true) {
    Eigen::Matrix<double, 5, 6> rows;
    for (int k = 1; k < 6; ++k)
      rows.row(k - 1) = (w.col(pick[static_cast<std::size_t>(k)]) - w.col(pick[0])).transpose();
    Eigen::FullPivLU<Eigen::Matrix<double, 5, 6>> lu(rows);
    if (lu.rank() == 5) {
      Eigen::Matrix<double, 6, 1> u = lu.kernel().col(0).normalized();
      double c = u.dot(w.col(pick[0]));
      const Eigen::VectorXd side = (u.transpose() * w).transpose().array() - c;
      const bool below = side.maxCoeff() <= 1e-12;
      const bool above = side.minCoeff() >= -1e-12;
      if (above && !below) c = -c;
      if (above || below) {
        if (c <= 1e-12) return 0.0;
        best = std::min(best, c);
      }
    }
    // the next six of n in lexicographic order
    int k = 5;
    while (k >= 0 && pick[static_cast<std::size_t>(k)] == n - 6 + k)
      --k;
    if (k < 0) break;
    ++pick[static_cast<std::size_t>(k)];
    for (int j = k + 1; j < 6; ++j)
      pick[static_cast<std::size_t>(j)] = pick[static_cast<std::size_t>(j - 1)] + 1;
  }
  return best == 1e300 ? 0.0 : best;
}

double brute_force_epsilon(const std::vector<Contact>& grasp, const QualityParams& p) {
  return brute_force_epsilon(grasp_wrenches(grasp, Eigen::Vector3d::Zero(), p));
}

TEST(ContactWrenches, EachEdgeIsAUnitNormalForceAndItsFrictionWithItsTorque) {
  const Contact c = on_sphere({1, 2, -0.5}, 0.04, 0.7);
  QualityParams p;
  p.torque_scale = 0.02;
  const Eigen::Vector3d centre(0.001, -0.002, 0.003);
  const Wrenches w = contact_wrenches(c, centre, p);
  ASSERT_EQ(w.cols(), p.cone_edges);
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    const Eigen::Vector3d f = w.col(j).head<3>();
    EXPECT_NEAR(f.dot(c.normal), 1.0, 1e-12);
    EXPECT_NEAR((f - c.normal).norm(), 0.7, 1e-12);
    const Eigen::Vector3d torque = (c.point - centre).cross(f) / 0.02;
    EXPECT_NEAR((w.col(j).tail<3>() - torque).norm(), 0.0, 1e-12);
  }
  Contact soft_contact = c;
  soft_contact.torsion = 0.005;
  const Wrenches soft = contact_wrenches(soft_contact, centre, p);
  ASSERT_EQ(soft.cols(), p.cone_edges + 2);
  const Eigen::Vector3d twist =
      soft.col(p.cone_edges).tail<3>() * 0.02 - (c.point - centre).cross(c.normal);
  EXPECT_NEAR((twist - 0.005 * c.normal).norm(), 0.0, 1e-12);
}

TEST(GraspQuality, AnAntipodalPinchOfPointContactsCannotResistATwistAboutItsAxis) {
  const std::vector<Contact> pinch{on_sphere({1, 0, 0}, 0.02, 0.8),
                                   on_sphere({-1, 0, 0}, 0.02, 0.8)};
  QualityParams p;
  const GraspQuality point = grasp_quality(pinch, Eigen::Vector3d::Zero(), p);
  EXPECT_FALSE(point.force_closure);
  EXPECT_EQ(point.epsilon, 0.0);
  EXPECT_EQ(point.volume, 0.0);
  // soft fingertips twist: the same pinch holds against every wrench
  std::vector<Contact> soft_pinch = pinch;
  for (Contact& c : soft_pinch)
    c.torsion = 0.004;
  const GraspQuality soft = grasp_quality(soft_pinch, Eigen::Vector3d::Zero(), p);
  EXPECT_TRUE(soft.force_closure);
  EXPECT_GT(soft.volume, 0.0);
  EXPECT_NEAR(soft.epsilon, brute_force_epsilon(soft_pinch, p), 1e-9);
}

TEST(GraspQuality, FingersOnOneSideAreNeverForceClosure) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  std::uniform_real_distribution<double> below(-1.0, -0.2);
  for (int c = 0; c < testing::property_cases(20); ++c) {
    std::vector<Contact> grasp;
    for (int k = 0; k < 4; ++k) {
      const double a = angle(rng);
      grasp.push_back(on_sphere({std::cos(a), std::sin(a), below(rng)}, 0.03, 0.3));
    }
    // every normal points up: nothing pulls the object up against them
    const GraspQuality q = grasp_quality(grasp, Eigen::Vector3d::Zero(), QualityParams{});
    EXPECT_FALSE(q.force_closure);
    EXPECT_EQ(q.epsilon, 0.0);
  }
}

TEST(GraspQuality, ASymmetricThreeFingerGraspHasTheEpsilonOfItsFacets) {
  const std::vector<Contact> grasp = three_on_the_equator(0.6);
  QualityParams p;
  p.torque_scale = 0.03;
  const GraspQuality q = grasp_quality(grasp, Eigen::Vector3d::Zero(), p);
  ASSERT_TRUE(q.force_closure);
  EXPECT_NEAR(q.epsilon, brute_force_epsilon(grasp, p), 1e-9);
  // turning the grasp about its axis by a third of a turn gives the same grasp
  std::vector<Contact> turned = grasp;
  std::rotate(turned.begin(), turned.begin() + 1, turned.end());
  EXPECT_NEAR(grasp_quality(turned, Eigen::Vector3d::Zero(), p).epsilon, q.epsilon, 1e-12);
  // frictionless fingers on a sphere all push through its centre: no torque at all
  const GraspQuality frictionless =
      grasp_quality(three_on_the_equator(0.0), Eigen::Vector3d::Zero(), p);
  EXPECT_FALSE(frictionless.force_closure);
}

// property: on seeded random grasps of a sphere, epsilon is the brute force's, and more friction
// and one more contact each give wrench spaces that contain the old one: epsilon never falls
TEST(GraspQuality, RandomGraspsMatchTheBruteForceAndMoreFrictionNeverLowersEpsilon) {
  std::mt19937_64 rng(41);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> friction(0.2, 0.8);
  const auto direction = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };
  int closures = 0;
  const int cases = testing::property_cases(25);
  for (int c = 0; c < cases; ++c) {
    std::vector<Contact> grasp;
    for (int k = 0; k < 3; ++k)
      grasp.push_back(on_sphere(direction(), 0.03, friction(rng)));
    QualityParams p;
    p.cone_edges = 4;  // 12 wrenches: the brute force tries 924 planes
    const GraspQuality q = grasp_quality(grasp, Eigen::Vector3d::Zero(), p);
    EXPECT_NEAR(q.epsilon, brute_force_epsilon(grasp, p), 1e-9);
    closures += q.force_closure ? 1 : 0;
    std::vector<Contact> rougher = grasp;
    for (Contact& k : rougher)
      k.friction *= 1.3;
    EXPECT_GE(grasp_quality(rougher, Eigen::Vector3d::Zero(), p).epsilon, q.epsilon - 1e-12);
    std::vector<Contact> more = grasp;
    more.push_back(on_sphere(direction(), 0.03, friction(rng)));
    const GraspQuality m = grasp_quality(more, Eigen::Vector3d::Zero(), p);
    EXPECT_GE(m.epsilon, q.epsilon - 1e-12);
    EXPECT_GE(m.volume, q.volume - 1e-15);
    EXPECT_TRUE(!q.force_closure || m.force_closure);
  }
  // the comparison is not only of zeros
  EXPECT_GE(closures, cases / 5);
  EXPECT_LE(closures, cases - cases / 5);
}

TEST(GraspQuality, RefusesParametersAndContactsOutOfRange) {
  const std::vector<Contact> grasp = three_on_the_equator(0.5);
  const Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  QualityParams p;
  p.cone_edges = 2;
  EXPECT_THROW((void)grasp_quality(grasp, centre, p), ConfigError);
  p = QualityParams{};
  p.torque_scale = 0.0;
  EXPECT_THROW((void)grasp_quality(grasp, centre, p), ConfigError);
  std::vector<Contact> bad = grasp;
  bad[2].torsion = -1.0;
  EXPECT_THROW((void)grasp_quality(bad, centre, QualityParams{}), ConfigError);
  bad = grasp;
  bad[1].normal = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW((void)grasp_quality(bad, centre, QualityParams{}), ConfigError);
  bad = grasp;
  bad[0].point.x() = std::nan("");
  EXPECT_THROW((void)grasp_quality(bad, centre, QualityParams{}), ConfigError);
  EXPECT_FALSE(grasp_quality({}, centre, QualityParams{}).force_closure);
}

}  // namespace
}  // namespace graspctl::quality
