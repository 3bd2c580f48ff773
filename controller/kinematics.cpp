#include "controller/kinematics.hpp"

#include <algorithm>

namespace graspctl {
namespace {

Eigen::Matrix3d rot_x(double a) noexcept {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_y(double a) noexcept {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// joint origins, link rotations and the tip of a finger in the palm frame
struct Chain {
  Eigen::Vector3d origin;                // abduction and base flexion joints [m]
  Eigen::Vector3d abduction_axis;        // palm frame
  Eigen::Vector3d flexion_axis;          // palm frame, common to the three flexion joints
  std::array<Eigen::Vector3d, 3> start;  // proximal end of each link [m]
  std::array<Eigen::Matrix3d, 4> rot;    // palm_R after abduction and after each link's joint
  Eigen::Vector3d tip;
};

Chain chain(const FingerModel& f, const Eigen::Vector3d& q) noexcept {
  Chain c;
  const Eigen::Matrix3d base = f.palm_T_base.linear();
  c.origin = f.palm_T_base.translation();
  c.rot[0] = base * rot_x(q(0));
  c.rot[1] = c.rot[0] * rot_y(q(1));
  c.rot[2] = c.rot[1] * rot_y(q(2));
  c.rot[3] = c.rot[2] * rot_y(f.distal_coupling * q(2));
  c.abduction_axis = base.col(0);
  c.flexion_axis = c.rot[0].col(1);
  c.start[0] = c.origin;
  c.start[1] = c.start[0] + c.rot[1].col(2) * f.links[0].length;
  c.start[2] = c.start[1] + c.rot[2].col(2) * f.links[1].length;
  c.tip = c.start[2] + c.rot[3].col(2) * f.links[2].length;
  return c;
}

// velocity Jacobian of a point p of link k (0 proximal, 1 medial, 2 distal)
Eigen::Matrix3d point_jacobian(const FingerModel& f, const Chain& c, int k,
                               const Eigen::Vector3d& p) noexcept {
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  j.col(0) = c.abduction_axis.cross(p - c.origin);
  j.col(1) = c.flexion_axis.cross(p - c.origin);
  if (k >= 1) j.col(2) += c.flexion_axis.cross(p - c.start[1]);
  if (k >= 2) j.col(2) += f.distal_coupling * c.flexion_axis.cross(p - c.start[2]);
  return j;
}

}  // namespace

Eigen::Vector3d fingertip_position(const FingerModel& finger, const Eigen::Vector3d& q) noexcept {
  return chain(finger, q).tip;
}

FingerFrames finger_frames(const FingerModel& finger, const Eigen::Vector3d& q) noexcept {
  const Chain c = chain(finger, q);
  FingerFrames out;
  // abduction and base flexion share the base origin; medial and distal sit at link ends
  const std::array<Eigen::Vector3d, kJointsPerFinger> joint_origin = {c.origin, c.origin,
                                                                      c.start[1], c.start[2]};
  for (int j = 0; j < kJointsPerFinger; ++j) {
    out.joint[static_cast<std::size_t>(j)] = Eigen::Isometry3d::Identity();
    out.joint[static_cast<std::size_t>(j)].linear() = c.rot[static_cast<std::size_t>(j)];
    out.joint[static_cast<std::size_t>(j)].translation() =
        joint_origin[static_cast<std::size_t>(j)];
  }
  for (int k = 0; k < kLinksPerFinger; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    out.link[ks] = Eigen::Isometry3d::Identity();
    out.link[ks].linear() = c.rot[ks + 1];
    out.link[ks].translation() = c.start[ks];
    out.com.col(k) =
        c.start[ks] + c.rot[ks + 1].col(2) * (finger.links[ks].com * finger.links[ks].length);
  }
  out.tip = c.tip;
  return out;
}

Eigen::Matrix3d fingertip_jacobian(const FingerModel& finger, const Eigen::Vector3d& q) noexcept {
  const Chain c = chain(finger, q);
  return point_jacobian(finger, c, 2, c.tip);
}

std::array<LinkJacobian, kLinksPerFinger> link_jacobians(const FingerModel& finger,
                                                         const Eigen::Vector3d& q) noexcept {
  const Chain c = chain(finger, q);
  std::array<LinkJacobian, kLinksPerFinger> out;
  for (int k = 0; k < kLinksPerFinger; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const Eigen::Vector3d com =
        c.start[ks] + c.rot[ks + 1].col(2) * (finger.links[ks].com * finger.links[ks].length);
    out[ks].topRows<3>() = point_jacobian(finger, c, k, com);
    // angular velocity: abduction and base flexion turn every link, medial the medial and distal
    // links, the distal joint (coupled) the distal link only
    Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
    w.col(0) = c.abduction_axis;
    w.col(1) = c.flexion_axis;
    if (k >= 1) w.col(2) += c.flexion_axis;
    if (k >= 2) w.col(2) += finger.distal_coupling * c.flexion_axis;
    out[ks].bottomRows<3>() = w;
  }
  return out;
}

Eigen::Vector3d fingertip_position(const HandModel& model, int f,
                                   const Eigen::Vector3d& q) noexcept {
  return fingertip_position(model.fingers()[static_cast<std::size_t>(f)], q);
}

FingerFrames finger_frames(const HandModel& model, int f, const Eigen::Vector3d& q) noexcept {
  return finger_frames(model.fingers()[static_cast<std::size_t>(f)], q);
}

Eigen::Matrix3d fingertip_jacobian(const HandModel& model, int f,
                                   const Eigen::Vector3d& q) noexcept {
  return fingertip_jacobian(model.fingers()[static_cast<std::size_t>(f)], q);
}

Eigen::Matrix<double, 3, kMaxFingers> fingertip_positions(const HandModel& model,
                                                          const FingerMatrix& q) noexcept {
  Eigen::Matrix<double, 3, kMaxFingers> out = Eigen::Matrix<double, 3, kMaxFingers>::Zero();
  for (int f = 0; f < model.finger_count(); ++f)
    out.col(f) = fingertip_position(model, f, q.col(f));
  return out;
}

Eigen::Vector3d clamp_to_joint_limits(const FingerModel& finger,
                                      const Eigen::Vector3d& q) noexcept {
  Eigen::Vector3d out;
  for (int j = 0; j < kDofPerFinger; ++j) {
    const JointLimits& l = finger.joints[static_cast<std::size_t>(j)];
    out(j) = std::clamp(q(j), l.lower, l.upper);
  }
  return out;
}

}  // namespace graspctl
