#include "quality/grasp_quality.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "controller/errors.hpp"
#include "quality/convex_hull.hpp"

namespace graspctl::quality {
namespace {

using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

void check(std::span<const Contact> contacts, const QualityParams& p) {
  if (p.cone_edges < 3 || p.cone_edges > 64)
    throw ConfigError(
        fmt::format("grasp quality: cone_edges: expected 3 to 64, found {}", p.cone_edges));
  if (!(p.torque_scale > 0.0 && std::isfinite(p.torque_scale)))
    throw ConfigError(fmt::format("grasp quality: torque_scale: expected a length > 0 m, found {}",
                                  p.torque_scale));
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    if (!c.point.allFinite() || !(c.friction >= 0.0 && std::isfinite(c.friction)) ||
        !(c.torsion >= 0.0 && std::isfinite(c.torsion)) ||
        !(std::abs(c.normal.norm() - 1.0) < 1e-6))
      throw ConfigError(fmt::format(
          "grasp quality: contact {}: expected a finite point, a unit normal, and a friction and "
          "a torsion >= 0",
          i));
  }
}

}  // namespace

Wrenches contact_wrenches(const Contact& contact, const Eigen::Vector3d& centre,
                          const QualityParams& p) {
  const Eigen::Vector3d n = contact.normal.normalized();
  // two tangents: any pair orthogonal to the normal (the cone is round)
  const Eigen::Vector3d t1 = n.unitOrthogonal();
  const Eigen::Vector3d t2 = n.cross(t1);
  const Eigen::Vector3d arm = contact.point - centre;
  const int torsion = contact.torsion > 0.0 ? 2 : 0;
  Wrenches w(6, p.cone_edges + torsion);
  for (int j = 0; j < p.cone_edges; ++j) {
    const double a = 2.0 * std::numbers::pi * j / p.cone_edges;
    const Eigen::Vector3d f = n + contact.friction * (std::cos(a) * t1 + std::sin(a) * t2);
    w.col(j) << f, arm.cross(f) / p.torque_scale;
  }
  // a soft contact also twists about its normal, either way
  for (int s = 0; s < torsion; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    w.col(p.cone_edges + s) << n, (arm.cross(n) + sign * contact.torsion * n) / p.torque_scale;
  }
  return w;
}

Wrenches grasp_wrenches(std::span<const Contact> contacts, const Eigen::Vector3d& centre,
                        const QualityParams& p) {
  std::vector<Wrenches> each;
  Eigen::Index columns = 0;
  for (const Contact& c : contacts) {
    each.push_back(contact_wrenches(c, centre, p));
    columns += each.back().cols();
  }
  Wrenches all(6, columns);
  Eigen::Index at = 0;
  for (const Wrenches& w : each) {
    all.middleCols(at, w.cols()) = w;
    at += w.cols();
  }
  return all;
}

GraspQuality grasp_quality(std::span<const Contact> contacts, const Eigen::Vector3d& centre,
                           const QualityParams& params) {
  check(contacts, params);
  GraspQuality q;
  if (contacts.empty()) return q;
  const Eigen::VectorXd origin = Eigen::VectorXd::Zero(6);
  const ConvexHull l1 = convex_hull(grasp_wrenches(contacts, centre, params));
  q.epsilon = inner_distance(l1, origin);
  q.volume = l1.volume;
  q.force_closure = q.epsilon > 0.0;
  return q;
}

}  // namespace graspctl::quality
