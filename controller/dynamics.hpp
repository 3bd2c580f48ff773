#pragma once
//! Rigid-body dynamics of the modular finger in actuated coordinates: M(q) ddq + c(q, dq) + g(q) =
//! tau, with the links' masses and inertias, the actuators' armature and the distal coupling. All
//! functions are noexcept, allocation-free and fixed-size; gravity is given in the palm frame
//! because the palm turns (top and side grasps).

#include <Eigen/Core>
#include <array>

#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! Standard gravity [m/s^2].
inline constexpr double kStandardGravity = 9.80665;

//! The 3x3 joint-space mass matrix of finger at q [kg m^2]: sum over the links of
//! m Jv^T Jv + Jw^T R I R^T Jw, plus the armature of each actuated joint on the diagonal. The
//! distal link moves with the medial coordinate through the coupling. Symmetric positive definite.
Eigen::Matrix3d mass_matrix(const FingerModel& finger, const Eigen::Vector3d& q) noexcept;

//! g(q): the joint torque that holds finger still at q against gravity palm_g (the gravity
//! acceleration expressed in the palm frame [m/s^2]) [Nm]. Eq. (1) adds it to the command.
Eigen::Vector3d gravity_torque(const FingerModel& finger, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& palm_g) noexcept;

//! c(q, dq) = C(q, dq) dq: the Coriolis and centrifugal torques of finger [Nm], from the
//! Christoffel symbols of mass_matrix() (its derivatives by central differences of step 1e-6 rad).
Eigen::Vector3d coriolis_torque(const FingerModel& finger, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& dq) noexcept;

//! Kinetic energy 1/2 dq^T M(q) dq of finger [J].
double kinetic_energy(const FingerModel& finger, const Eigen::Vector3d& q,
                      const Eigen::Vector3d& dq) noexcept;

//! Potential energy of finger's links in gravity palm_g, relative to the palm origin [J].
double potential_energy(const FingerModel& finger, const Eigen::Vector3d& q,
                        const Eigen::Vector3d& palm_g) noexcept;

//! The quantities of one finger that a control cycle needs, computed once per cycle.
struct FingerKinematics {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();               //!< fingertip centre, palm frame [m]
  Eigen::Vector3d tip_velocity = Eigen::Vector3d::Zero();      //!< J dq [m/s]
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();          //!< fingertip Jacobian [m/rad]
  Eigen::Matrix3d mass = Eigen::Matrix3d::Identity();          //!< joint-space mass matrix [kg m^2]
  Eigen::Matrix3d mass_inverse = Eigen::Matrix3d::Identity();  //!< its inverse [1/(kg m^2)]
};

//! One FingerKinematics per finger of the hand (entries beyond the finger count are unused).
using HandKinematics = std::array<FingerKinematics, kMaxFingers>;

//! Fills out for every finger of model from the measured q and dq (3 x kMaxFingers).
void compute_hand_kinematics(const HandModel& model, const FingerMatrix& q, const FingerMatrix& dq,
                             HandKinematics& out) noexcept;

}  // namespace graspctl
