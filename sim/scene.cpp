#include "sim/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "controller/errors.hpp"
#include "sim/ode_scene.hpp"
#ifdef GRASPCTL_HAVE_MUJOCO
#include "sim/mujoco_scene.hpp"
#endif

namespace graspctl::sim {
namespace {

// distance from point p to the segment from a to a + d [m]
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& d) {
  const double dd = d.squaredNorm();
  const double s = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p - (a + s * d)).norm();
}

void check_physics(const PhysicsParams& physics) {
  if (!(physics.step > 0.0 && physics.step <= 0.002))
    throw ConfigError(
        fmt::format("simulation: physics step {} s is outside (0, 0.002]", physics.step));
  if (!(physics.joint_error_time >= physics.step && physics.joint_error_time <= 0.1))
    throw ConfigError(fmt::format("simulation: joint error time {} s is outside [step, 0.1]",
                                  physics.joint_error_time));
}

void check_initial_posture(const FingerModel& fm, const Eigen::Vector3d& q) {
  for (int j = 0; j < kDofPerFinger; ++j) {
    const JointLimits& lim = fm.joints[static_cast<std::size_t>(j)];
    if (!(q(j) >= lim.lower - 1e-9 && q(j) <= lim.upper + 1e-9))
      throw ConfigError(
          fmt::format("simulation: initial position {:.3f} rad of {} joint {} is "
                      "outside its limits [{:.3f}, {:.3f}]",
                      q(j), fm.name, j, lim.lower, lim.upper));
  }
}

}  // namespace

bool engine_available(Engine engine) noexcept {
#ifdef GRASPCTL_HAVE_MUJOCO
  (void)engine;
  return true;
#else
  return engine == Engine::kOde;
#endif
}

void require_engine(Engine engine) {
  if (!engine_available(engine))
    throw ConfigError(fmt::format(
        "simulation: engine '{}' is not in this build of graspctl (CMake did not find MuJoCo: "
        "install libmujoco-dev and build again); the engine 'ode' is always there",
        to_string(engine)));
}

std::unique_ptr<Scene> make_scene(const SceneSetup& setup, const PhysicsParams& physics,
                                  Engine engine) {
  require_engine(engine);
#ifdef GRASPCTL_HAVE_MUJOCO
  if (engine == Engine::kMujoco) return std::make_unique<MujocoScene>(setup, physics);
#endif
  return std::make_unique<OdeScene>(setup, physics);
}

Scene::Scene(const SceneSetup& setup, const PhysicsParams& physics)
    : hand_(setup.hand), physics_(physics), has_object_(setup.object != nullptr) {
  if (hand_ == nullptr) throw ConfigError("simulation: the scene has no hand model");
  check_physics(physics_);
  std::vector<int> fingers = setup.fingers;
  if (fingers.empty())
    for (int f = 0; f < hand_->finger_count(); ++f)
      fingers.push_back(f);
  q_initial_ = setup.q_initial;
  for (int f : fingers) {
    if (f < 0 || f >= hand_->finger_count())
      throw ConfigError(fmt::format("simulation: finger {} is not in the hand model", f));
    check_initial_posture(hand_->finger(f), setup.q_initial.col(f));
    mounted_[static_cast<std::size_t>(f)] = true;
  }
  for (int f = 0; f < hand_->finger_count(); ++f)
    if (mounted_[static_cast<std::size_t>(f)]) mounted_list_.push_back(f);
}

Scene::~Scene() = default;

bool Scene::mounted(int f) const noexcept {
  return f >= 0 && f < kMaxFingers && mounted_[static_cast<std::size_t>(f)];
}

void Scene::set_external_force(int f, const Eigen::Vector3d& force) noexcept {
  if (f >= 0 && f < kMaxFingers) external_force_[static_cast<std::size_t>(f)] = force;
}

void Scene::set_object_force(const Eigen::Vector3d& force,
                             const Eigen::Vector3d& from_com) noexcept {
  object_force_ = force;
  object_force_from_ = from_com;
}

Eigen::Vector3d Scene::fingertip(int f) const noexcept {
  if (!mounted(f)) return Eigen::Vector3d::Constant(std::nan(""));
  const LinkModel& lm = hand_->finger(f).links[2];
  return link_pose(f, 2) * Eigen::Vector3d(0, 0, (1.0 - lm.com) * lm.length);
}

void Scene::add_load(int finger, int link, const Eigen::Vector3d& position,
                     const Eigen::Vector3d& f, const Eigen::Vector3d& couple) noexcept {
  const FingerModel& fm = hand_->finger(finger);
  // joint axes and anchors in the world: abduction about the palm-fixed base x axis, the
  // flexion joints about their links' y axes
  const Eigen::Isometry3d proximal = link_pose(finger, 0);
  const Eigen::Isometry3d medial = link_pose(finger, 1);
  const Eigen::Isometry3d distal = link_pose(finger, 2);
  const Eigen::Vector3d p0 =
      proximal * Eigen::Vector3d(0, 0, -fm.links[0].com * fm.links[0].length);
  const Eigen::Vector3d p1 = medial * Eigen::Vector3d(0, 0, -fm.links[1].com * fm.links[1].length);
  const Eigen::Vector3d p2 = distal * Eigen::Vector3d(0, 0, -fm.links[2].com * fm.links[2].length);
  const Eigen::Vector3d abduction_axis = (palm_pose() * fm.palm_T_base).linear().col(0);
  auto moment = [&](const Eigen::Vector3d& axis, const Eigen::Vector3d& anchor) {
    return axis.dot((position - anchor).cross(f) + couple);
  };
  contact_torque_(0, finger) += moment(abduction_axis, p0);
  contact_torque_(1, finger) += moment(proximal.linear().col(1), p0);
  if (link >= 1) contact_torque_(2, finger) += moment(medial.linear().col(1), p1);
  // the tendon passes the distal joint's load to the medial actuator
  if (link >= 2)
    contact_torque_(2, finger) += fm.distal_coupling * moment(distal.linear().col(1), p2);
}

void Scene::add_external_pushes() noexcept {
  // an operator's push on a fingertip loads the finger's joints like a contact
  for (int f : mounted_list_) {
    const Eigen::Vector3d& push = external_force_[static_cast<std::size_t>(f)];
    if (!push.isZero()) add_load(f, 2, fingertip(f), push, Eigen::Vector3d::Zero());
  }
}

double Scene::hand_clearance(const Eigen::Vector3d& palm_path) const noexcept {
  if (!has_object_) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d com = object_com();
  const Eigen::Isometry3d palm = palm_pose();
  const Eigen::Vector3d palm_centre = palm_body_pose(hand_->palm(), palm).translation();
  double clearance = segment_distance(com, palm_centre, palm_path) -
                     0.5 * hand_->palm().size.norm() - object_bound_;
  for (int f : mounted_list_) {
    const FingerModel& fm = hand_->finger(f);
    // the farthest any point of the finger gets from its base joint: the links stretched out
    double length = 0.0;
    double thickness = fm.tip_radius;
    for (const LinkModel& l : fm.links) {
      length += l.length;
      thickness = std::max(thickness, l.radius);
    }
    const double reach = length + thickness;
    const Eigen::Vector3d base = (palm * fm.palm_T_base).translation();
    clearance = std::min(clearance, segment_distance(com, base, palm_path) - reach - object_bound_);
  }
  return clearance;
}

std::array<Eigen::Isometry3d, 4> finger_frames(const HandModel& hand, int f,
                                               const Eigen::Isometry3d& world_T_palm,
                                               const Eigen::Vector3d& q) {
  const FingerModel& fm = hand.finger(f);
  std::array<Eigen::Isometry3d, 4> out;
  Eigen::Isometry3d t = world_T_palm * fm.palm_T_base;
  // abduction about the base x axis, then flexion about the abducted y axis
  t.rotate(Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitX()));
  t.rotate(Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitY()));
  out[0] = t;
  t.translate(Eigen::Vector3d(0, 0, fm.links[0].length));
  t.rotate(Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitY()));
  out[1] = t;
  t.translate(Eigen::Vector3d(0, 0, fm.links[1].length));
  t.rotate(Eigen::AngleAxisd(fm.distal_coupling * q[2], Eigen::Vector3d::UnitY()));
  out[2] = t;
  t.translate(Eigen::Vector3d(0, 0, fm.links[2].length));
  out[3] = t;
  return out;
}

Eigen::Isometry3d palm_body_pose(const PalmModel& palm, const Eigen::Isometry3d& world_T_palm) {
  return world_T_palm * Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.5 * palm.size.z()));
}

double part_volume(const ObjectPart& p) noexcept {
  const double r = p.size.x();
  switch (p.shape) {
    case Shape::kBox:
      return p.size.x() * p.size.y() * p.size.z();
    case Shape::kSphere:
      return 4.0 / 3.0 * std::numbers::pi * r * r * r;
    case Shape::kCylinder:
      return std::numbers::pi * r * r * p.size.z();
    case Shape::kCapsule:
      return std::numbers::pi * r * r * p.size.z() + 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  return 0.0;
}

double part_bounding_radius(const ObjectPart& p) noexcept {
  const double r = p.size.x();
  switch (p.shape) {
    case Shape::kBox:
      return 0.5 * p.size.norm();
    case Shape::kSphere:
      return r;
    case Shape::kCylinder:
      return std::hypot(r, 0.5 * p.size.z());
    case Shape::kCapsule:
      return 0.5 * p.size.z() + r;
  }
  return 0.0;
}

ShapeSnapshot table_shape() {
  ShapeSnapshot table;
  table.body = "table";
  table.shape = Shape::kBox;
  table.size = {0.6, 0.6, 0.02};
  table.world_T_shape = Eigen::Translation3d(0, 0, -0.01) * Eigen::Isometry3d::Identity();
  table.colour = {0.80F, 0.72F, 0.60F, 1.0F};
  return table;
}

}  // namespace graspctl::sim
