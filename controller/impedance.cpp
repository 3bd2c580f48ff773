#include "controller/impedance.hpp"

namespace graspctl {

void add_joint_impedance(const Eigen::Vector3d& q, const Eigen::Vector3d& dq,
                         const Eigen::Vector3d& q_d, double kp, double kd,
                         Eigen::Vector3d& tau) noexcept {
  tau.noalias() += kp * (q_d - q) - kd * dq;
}

void add_cartesian_impedance(const FingerKinematics& k, const Eigen::Vector3d& dq,
                             const Eigen::Vector3d& x_d, const Eigen::Vector3d& v_d,
                             const CartesianGains& gains, Eigen::Vector3d& tau) noexcept {
  const Eigen::Vector3d force =
      gains.stiffness * (x_d - k.tip) + gains.damping * (v_d - k.tip_velocity);
  tau.noalias() += k.jacobian.transpose() * force;
  // the Cartesian damping leaves joint motion along a singular direction undamped
  tau.noalias() -= gains.joint_damping * dq;
}

void add_line_guide(const FingerKinematics& k, const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& d, const Eigen::Vector3d* grasped, double stiffness,
                    double damping, Eigen::Vector3d& tau) noexcept {
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - d * d.transpose();
  Eigen::Vector3d force = across * (stiffness * (origin - k.tip) - damping * k.tip_velocity);
  if (grasped != nullptr)
    force.noalias() += d * (d.dot(stiffness * (*grasped - k.tip) - damping * k.tip_velocity));
  tau.noalias() += k.jacobian.transpose() * force;
}

void apply_torque_feedback(const FingerMatrix& tau_c, const FingerMatrix& tau_ext, double k_tau,
                           int n, FingerMatrix& out) noexcept {
  out.setZero();
  out.leftCols(n) = tau_c.leftCols(n) + (k_tau - 1.0) * tau_ext.leftCols(n);
}

}  // namespace graspctl
