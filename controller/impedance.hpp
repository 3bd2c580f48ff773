#pragma once
//! The per-finger control laws that the grasp controller composes each cycle (eq. 1, 11: a
//! finger's torque is its law's term, the springs' -dV/dtheta, damping and gravity g(theta)),
//! and the joint torque feedback of eq. (14) and (18). Each law adds its torque [Nm] to tau.

#include <Eigen/Core>

#include "controller/dynamics.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! Joint impedance about q_d: tau += k_p (q_d - q) - k_d dq. With k_p = 0 and q_d = q(t_c) it is
//! the compliant finger of Section III, damped only.
void add_joint_impedance(const Eigen::Vector3d& q, const Eigen::Vector3d& dq,
                         const Eigen::Vector3d& q_d, double kp, double kd,
                         Eigen::Vector3d& tau) noexcept;

//! Gains of a joint-torque based Cartesian impedance at the fingertip.
struct CartesianGains {
  double stiffness = 0.0;      //!< [N/m]
  double damping = 0.0;        //!< [N s/m]
  double joint_damping = 0.0;  //!< on every joint, for what the Cartesian damping leaves [Nm s]
};

//! Cartesian impedance: tau += J^T (K (x_d - x) + D (v_d - v)) - d_j dq.
void add_cartesian_impedance(const FingerKinematics& k, const Eigen::Vector3d& dq,
                             const Eigen::Vector3d& x_d, const Eigen::Vector3d& v_d,
                             const CartesianGains& gains, Eigen::Vector3d& tau) noexcept;

//! The guide that keeps a fingertip on its planned line through origin with direction d:
//! F = P (K (origin - x) - D v), P = I - d d^T, so that the springs alone move it along the line;
//! with a grasped point, also along the line towards it (a grasp's spring forces are internal
//! and leave the whole grasp free to drift along the lines). tau += J^T F.
void add_line_guide(const FingerKinematics& k, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& d, const Eigen::Vector3d* grasped, double stiffness,
                    double damping, Eigen::Vector3d& tau) noexcept;

//! Eq. (14), (18): tau = K_tau tau_c + (1 - K_tau) tau_j with tau_j = tau_c - tau_ext, for the
//! first n fingers; the other columns of out are zero.
void apply_torque_feedback(const FingerMatrix& tau_c, const FingerMatrix& tau_ext, double k_tau,
                           int n, FingerMatrix& out) noexcept;

}  // namespace graspctl
