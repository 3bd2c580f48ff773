#pragma once
//! Forward kinematics of the modular finger and of the hand, in the palm frame.
//!
//! A finger has four joints and three actuated coordinates q = (abduction, base flexion, medial
//! flexion); the distal joint turns by distal_coupling * q(2). In the finger's base frame (see
//! FingerModel) abduction turns about x, then base flexion about the abducted y, medial flexion
//! about the same y at the end of the proximal link, and the distal joint about that y at the end
//! of the medial link. Every function is noexcept, allocation-free and uses fixed-size Eigen types;
//! a finger index must be valid for the model (it is not checked).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! The frames of one finger at one posture, all in the palm frame.
struct FingerFrames {
  //! palm_T_joint for abduction, base flexion, medial and distal joint: origin on the joint axis,
  //! orientation after that joint's rotation. The axis of joint 0 is its frame's x, the axes of
  //! joints 1 to 3 their frame's y. (4)
  std::array<Eigen::Isometry3d, kJointsPerFinger> joint;
  //! palm_T_link for the proximal, medial and distal link: origin at the link's proximal joint, z
  //! along the link towards the fingertip (the axis of its capsule). (3)
  std::array<Eigen::Isometry3d, kLinksPerFinger> link;
  //! Centre of mass of each link [m] (3 x 3, column k is link k).
  Eigen::Matrix3d com;
  //! Fingertip centre (the centre of the fingertip sphere) [m].
  Eigen::Vector3d tip;
};

//! Fingertip centre of finger at actuated joints q, in the palm frame [m].
Eigen::Vector3d fingertip_position(const FingerModel& finger, const Eigen::Vector3d& q) noexcept;
//! Every joint and link frame of finger at q, in the palm frame.
FingerFrames finger_frames(const FingerModel& finger, const Eigen::Vector3d& q) noexcept;
//! The 3x3 fingertip Jacobian in actuated coordinates: d tip / d q in the palm frame [m/rad]. The
//! distal coupling is included in the medial column.
Eigen::Matrix3d fingertip_jacobian(const FingerModel& finger, const Eigen::Vector3d& q) noexcept;

//! Linear (rows 0-2) and angular (rows 3-5) velocity Jacobians of link k's centre of mass in the
//! palm frame, in actuated coordinates (6 x 3).
using LinkJacobian = Eigen::Matrix<double, 6, kDofPerFinger>;
//! The three link Jacobians of finger at q.
std::array<LinkJacobian, kLinksPerFinger> link_jacobians(const FingerModel& finger,
                                                         const Eigen::Vector3d& q) noexcept;

//! The same for finger f of a hand model.
Eigen::Vector3d fingertip_position(const HandModel& model, int f,
                                   const Eigen::Vector3d& q) noexcept;
FingerFrames finger_frames(const HandModel& model, int f, const Eigen::Vector3d& q) noexcept;
Eigen::Matrix3d fingertip_jacobian(const HandModel& model, int f,
                                   const Eigen::Vector3d& q) noexcept;

//! Fingertip centres of every finger of the hand at joints q [m] (3 x kMaxFingers; columns beyond
//! the hand's finger count are zero).
Eigen::Matrix<double, 3, kMaxFingers> fingertip_positions(const HandModel& model,
                                                          const FingerMatrix& q) noexcept;

//! Clamps each actuated joint of q into finger's joint limits.
Eigen::Vector3d clamp_to_joint_limits(const FingerModel& finger, const Eigen::Vector3d& q) noexcept;

}  // namespace graspctl
