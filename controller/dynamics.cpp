#include "controller/dynamics.hpp"

#include "controller/kinematics.hpp"

namespace graspctl {
namespace {

// step of the central differences of the mass matrix [rad]
constexpr double kMassStep = 1e-6;

}  // namespace

Eigen::Matrix3d mass_matrix(const FingerModel& finger, const Eigen::Vector3d& q) noexcept {
  const std::array<LinkJacobian, kLinksPerFinger> jac = link_jacobians(finger, q);
  const FingerFrames frames = finger_frames(finger, q);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int k = 0; k < kLinksPerFinger; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const LinkModel& link = finger.links[ks];
    const Eigen::Matrix3d jv = jac[ks].topRows<3>();
    const Eigen::Matrix3d jw = jac[ks].bottomRows<3>();
    const Eigen::Matrix3d r = frames.link[ks].linear();
    // the principal axes of a link are its own frame's axes
    const Eigen::Matrix3d inertia = r * link.inertia.asDiagonal() * r.transpose();
    m.noalias() += link.mass * jv.transpose() * jv;
    m.noalias() += jw.transpose() * inertia * jw;
  }
  for (int j = 0; j < kDofPerFinger; ++j)
    m(j, j) += finger.joints[static_cast<std::size_t>(j)].armature;
  // symmetric by construction; remove rounding asymmetry
  return 0.5 * (m + m.transpose());
}

Eigen::Vector3d gravity_torque(const FingerModel& finger, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& palm_g) noexcept {
  const std::array<LinkJacobian, kLinksPerFinger> jac = link_jacobians(finger, q);
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  // gravity exerts J^T m g on the joints; holding still takes its negative
  for (int k = 0; k < kLinksPerFinger; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    tau.noalias() -= jac[ks].topRows<3>().transpose() * (finger.links[ks].mass * palm_g);
  }
  return tau;
}

Eigen::Vector3d coriolis_torque(const FingerModel& finger, const Eigen::Vector3d& q,
                                const Eigen::Vector3d& dq) noexcept {
  // c = Mdot dq - 1/2 [dq^T dM/dq_k dq]_k, with Mdot = sum_k dM/dq_k dq_k
  std::array<Eigen::Matrix3d, kDofPerFinger> dm;
  for (int k = 0; k < kDofPerFinger; ++k) {
    Eigen::Vector3d qp = q;
    Eigen::Vector3d qm = q;
    qp(k) += kMassStep;
    qm(k) -= kMassStep;
    dm[static_cast<std::size_t>(k)] =
        (mass_matrix(finger, qp) - mass_matrix(finger, qm)) / (2.0 * kMassStep);
  }
  Eigen::Matrix3d mdot = Eigen::Matrix3d::Zero();
  for (int k = 0; k < kDofPerFinger; ++k)
    mdot += dm[static_cast<std::size_t>(k)] * dq(k);
  Eigen::Vector3d c = mdot * dq;
  for (int k = 0; k < kDofPerFinger; ++k)
    c(k) -= 0.5 * dq.dot(dm[static_cast<std::size_t>(k)] * dq);
  return c;
}

double kinetic_energy(const FingerModel& finger, const Eigen::Vector3d& q,
                      const Eigen::Vector3d& dq) noexcept {
  return 0.5 * dq.dot(mass_matrix(finger, q) * dq);
}

double potential_energy(const FingerModel& finger, const Eigen::Vector3d& q,
                        const Eigen::Vector3d& palm_g) noexcept {
  const FingerFrames frames = finger_frames(finger, q);
  double v = 0.0;
  for (int k = 0; k < kLinksPerFinger; ++k)
    v -= finger.links[static_cast<std::size_t>(k)].mass * palm_g.dot(frames.com.col(k));
  return v;
}

void compute_hand_kinematics(const HandModel& model, const FingerMatrix& q, const FingerMatrix& dq,
                             HandKinematics& out) noexcept {
  for (int f = 0; f < model.finger_count(); ++f) {
    const FingerModel& finger = model.fingers()[static_cast<std::size_t>(f)];
    FingerKinematics& k = out[static_cast<std::size_t>(f)];
    const Eigen::Vector3d qf = q.col(f);
    k.tip = fingertip_position(finger, qf);
    k.jacobian = fingertip_jacobian(finger, qf);
    k.tip_velocity = k.jacobian * dq.col(f);
    k.mass = mass_matrix(finger, qf);
    // 3x3 SPD: the closed-form inverse is exact enough and allocation-free
    k.mass_inverse = k.mass.inverse();
  }
}

}  // namespace graspctl
