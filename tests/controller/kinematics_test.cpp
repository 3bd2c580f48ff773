// Kinematics and dynamics of the modular finger: the frames agree with the fingertip, the
// Jacobians with finite differences of the forward kinematics, the mass matrix is symmetric
// positive definite and gives the links' kinetic energy, gravity torques are the gradient of the
// potential energy, and the Coriolis term keeps the energy of free motion constant.
#include "controller/kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "controller/dynamics.hpp"
#include "protocol/data_files.hpp"
#include "tests/controller/property.hpp"

namespace graspctl {
namespace {

using testing::property_cases;
using testing::random_posture;

TEST(Kinematics, StraightFingerPointsAlongItsBaseAxis) {
  for (const FingerModel& f : default_hand_model().fingers()) {
    const double length = f.links[0].length + f.links[1].length + f.links[2].length;
    const Eigen::Vector3d expected =
        f.palm_T_base.translation() + f.palm_T_base.linear().col(2) * length;
    EXPECT_LT((fingertip_position(f, Eigen::Vector3d::Zero()) - expected).norm(), 1e-12) << f.name;
  }
}

TEST(Kinematics, FlexionBendsTowardsTheBaseXAxisAndAbductionAboutIt) {
  const FingerModel& f = default_hand_model().finger(default_hand_model().finger_index("index"));
  const Eigen::Vector3d base_x = f.palm_T_base.linear().col(0);
  const Eigen::Vector3d straight = fingertip_position(f, Eigen::Vector3d::Zero());
  const Eigen::Vector3d bent = fingertip_position(f, Eigen::Vector3d(0.0, 0.5, 0.0));
  EXPECT_GT((bent - straight).dot(base_x), 0.02);
  // abduction turns about base x: the tip keeps its distance to that axis's line
  const Eigen::Vector3d o = f.palm_T_base.translation();
  auto axis_distance = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - o;
    return (d - d.dot(base_x) * base_x).norm();
  };
  const Eigen::Vector3d abducted = fingertip_position(f, Eigen::Vector3d(0.2, 0.3, 0.4));
  const Eigen::Vector3d plain = fingertip_position(f, Eigen::Vector3d(0.0, 0.3, 0.4));
  EXPECT_NEAR(axis_distance(abducted), axis_distance(plain), 1e-12);
  EXPECT_GT((abducted - plain).norm(), 0.005);
}

TEST(Kinematics, FramesChainTheLinksToTheFingertip) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < property_cases(500); ++i) {
    const FingerModel& f = default_hand_model().finger(i % default_hand_model().finger_count());
    const Eigen::Vector3d q = random_posture(f, rng);
    const FingerFrames fr = finger_frames(f, q);
    for (int k = 0; k < kLinksPerFinger; ++k) {
      const Eigen::Vector3d end =
          fr.link[static_cast<std::size_t>(k)] *
          Eigen::Vector3d(0, 0, f.links[static_cast<std::size_t>(k)].length);
      const Eigen::Vector3d next =
          k + 1 < kLinksPerFinger ? fr.link[static_cast<std::size_t>(k) + 1].translation() : fr.tip;
      ASSERT_LT((end - next).norm(), 1e-12);
      // each link frame is a rotation
      const Eigen::Matrix3d r = fr.link[static_cast<std::size_t>(k)].linear();
      ASSERT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    }
    ASSERT_LT((fr.joint[2].translation() - fr.link[1].translation()).norm(), 1e-12);
    ASSERT_LT((fr.joint[3].translation() - fr.link[2].translation()).norm(), 1e-12);
    // the distal joint turns by coupling * medial relative to the medial link
    const Eigen::AngleAxisd rel(fr.link[1].linear().transpose() * fr.link[2].linear());
    ASSERT_NEAR(rel.angle(), std::abs(f.distal_coupling * q(2)), 1e-9);
    ASSERT_LT((fr.tip - fingertip_position(f, q)).norm(), 1e-15);
  }
}

// property: the Jacobian is the derivative of the forward kinematics
TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(21);
  const double h = 1e-6;
  for (int i = 0; i < property_cases(3000); ++i) {
    const FingerModel& f = default_hand_model().finger(i % default_hand_model().finger_count());
    const Eigen::Vector3d q = random_posture(f, rng);
    const Eigen::Matrix3d j = fingertip_jacobian(f, q);
    for (int c = 0; c < kDofPerFinger; ++c) {
      Eigen::Vector3d qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      const Eigen::Vector3d fd = (fingertip_position(f, qp) - fingertip_position(f, qm)) / (2 * h);
      ASSERT_LT((fd - j.col(c)).norm(), 1e-8) << "case " << i << " column " << c;
    }
  }
}

// property: the link Jacobians are the derivatives of the link frames (position and rotation)
TEST(Kinematics, LinkJacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(22);
  const double h = 1e-6;
  for (int i = 0; i < property_cases(1000); ++i) {
    const FingerModel& f = default_hand_model().finger(i % default_hand_model().finger_count());
    const Eigen::Vector3d q = random_posture(f, rng);
    const auto jac = link_jacobians(f, q);
    for (int c = 0; c < kDofPerFinger; ++c) {
      Eigen::Vector3d qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      const FingerFrames fp = finger_frames(f, qp);
      const FingerFrames fm = finger_frames(f, qm);
      for (int k = 0; k < kLinksPerFinger; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const Eigen::Vector3d v = (fp.com.col(k) - fm.com.col(k)) / (2 * h);
        ASSERT_LT((v - jac[ks].block<3, 1>(0, c)).norm(), 1e-8);
        // angular velocity from dR R^T
        const Eigen::Matrix3d dr = (fp.link[ks].linear() - fm.link[ks].linear()) / (2 * h);
        const Eigen::Matrix3d w = dr * finger_frames(f, q).link[ks].linear().transpose();
        const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
        ASSERT_LT((omega - jac[ks].block<3, 1>(3, c)).norm(), 1e-7);
      }
    }
  }
}

// property: M(q) is symmetric positive definite over the whole joint range
TEST(Dynamics, MassMatrixIsSymmetricPositiveDefiniteAcrossTheRange) {
  std::mt19937_64 rng(31);
  double smallest = 1e9;
  for (int i = 0; i < property_cases(3000); ++i) {
    const FingerModel& f = default_hand_model().finger(i % default_hand_model().finger_count());
    const Eigen::Vector3d q = random_posture(f, rng);
    const Eigen::Matrix3d m = mass_matrix(f, q);
    ASSERT_LT((m - m.transpose()).norm(), 1e-18);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
    ASSERT_GT(es.eigenvalues().minCoeff(), 0.0) << "case " << i;
    smallest = std::min(smallest, es.eigenvalues().minCoeff());
  }
  // the armature alone bounds the smallest eigenvalue from below
  EXPECT_GT(smallest, 0.5e-5);
  // and at the limits' corners too
  const FingerModel& f = default_hand_model().finger(0);
  for (double a : {f.joints[0].lower, f.joints[0].upper})
    for (double b : {f.joints[1].lower, f.joints[1].upper})
      for (double c : {f.joints[2].lower, f.joints[2].upper})
        EXPECT_TRUE(mass_matrix(f, Eigen::Vector3d(a, b, c)).llt().info() == Eigen::Success);
}

// property: 1/2 dq^T M dq is the links' kinetic energy from the motion of their frames
TEST(Dynamics, MassMatrixGivesTheLinksKineticEnergy) {
  std::mt19937_64 rng(32);
  std::normal_distribution<double> speed(0.0, 2.0);
  const double h = 1e-6;
  for (int i = 0; i < property_cases(1000); ++i) {
    const FingerModel& f = default_hand_model().finger(i % default_hand_model().finger_count());
    const Eigen::Vector3d q = random_posture(f, rng);
    const Eigen::Vector3d dq(speed(rng), speed(rng), speed(rng));
    const FingerFrames a = finger_frames(f, q - h * dq);
    const FingerFrames b = finger_frames(f, q + h * dq);
    const FingerFrames c = finger_frames(f, q);
    double t = 0.0;
    for (int k = 0; k < kLinksPerFinger; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const Eigen::Vector3d v = (b.com.col(k) - a.com.col(k)) / (2 * h);
      const Eigen::Matrix3d w =
          (b.link[ks].linear() - a.link[ks].linear()) / (2 * h) * c.link[ks].linear().transpose();
      const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
      const Eigen::Vector3d body = c.link[ks].linear().transpose() * omega;
      t += 0.5 * f.links[ks].mass * v.squaredNorm() +
           0.5 * body.dot(f.links[ks].inertia.cwiseProduct(body));
    }
    // the actuators' rotors turn with the actuated joints
    for (int j = 0; j < kDofPerFinger; ++j)
      t += 0.5 * f.joints[static_cast<std::size_t>(j)].armature * dq(j) * dq(j);
    ASSERT_NEAR(kinetic_energy(f, q, dq), t, 1e-9 * (1.0 + t)) << "case " << i;
  }
}

// property: g(q) is the gradient of the potential energy, for gravity in any palm direction
TEST(Dynamics, GravityTorqueIsThePotentialGradient) {
  std::mt19937_64 rng(33);
  std::normal_distribution<double> n(0.0, 1.0);
  const double h = 1e-6;
  for (int i = 0; i < property_cases(2000); ++i) {
    const FingerModel& f = default_hand_model().finger(i % default_hand_model().finger_count());
    const Eigen::Vector3d q = random_posture(f, rng);
    const Eigen::Vector3d g =
        Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * kStandardGravity;
    const Eigen::Vector3d tau = gravity_torque(f, q, g);
    for (int c = 0; c < kDofPerFinger; ++c) {
      Eigen::Vector3d qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      const double fd = (potential_energy(f, qp, g) - potential_energy(f, qm, g)) / (2 * h);
      ASSERT_NEAR(tau(c), fd, 1e-8);
    }
  }
  // palm facing down, straight finger hanging: base flexion carries no gravity torque about a
  // vertical line, while a horizontal finger does
  const FingerModel& f = default_hand_model().finger(1);
  const Eigen::Vector3d down = f.palm_T_base.linear().col(2) * kStandardGravity;
  EXPECT_NEAR(gravity_torque(f, Eigen::Vector3d::Zero(), down).norm(), 0.0, 1e-12);
  const Eigen::Vector3d across = f.palm_T_base.linear().col(0) * kStandardGravity;
  EXPECT_GT(std::abs(gravity_torque(f, Eigen::Vector3d::Zero(), across)(1)), 0.02);
}

// property: with no input and no friction, M ddq + c = 0 conserves the kinetic energy
TEST(Dynamics, CoriolisTermConservesEnergyOfFreeMotion) {
  std::mt19937_64 rng(34);
  std::normal_distribution<double> speed(0.0, 3.0);
  for (int i = 0; i < property_cases(20); ++i) {
    const FingerModel& f = default_hand_model().finger(i % default_hand_model().finger_count());
    Eigen::Vector3d q = random_posture(f, rng);
    Eigen::Vector3d dq(speed(rng), speed(rng), speed(rng));
    const double e0 = kinetic_energy(f, q, dq);
    auto acc = [&](const Eigen::Vector3d& qq, const Eigen::Vector3d& vv) {
      return Eigen::Vector3d(mass_matrix(f, qq).ldlt().solve(-coriolis_torque(f, qq, vv)));
    };
    const double dt = 1e-4;
    for (int s = 0; s < 1000; ++s) {
      // classical Runge-Kutta
      const Eigen::Vector3d k1q = dq, k1v = acc(q, dq);
      const Eigen::Vector3d k2q = dq + 0.5 * dt * k1v, k2v = acc(q + 0.5 * dt * k1q, k2q);
      const Eigen::Vector3d k3q = dq + 0.5 * dt * k2v, k3v = acc(q + 0.5 * dt * k2q, k3q);
      const Eigen::Vector3d k4q = dq + dt * k3v, k4v = acc(q + dt * k3q, k4q);
      q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      dq += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    // only the integrator's error remains
    EXPECT_NEAR(kinetic_energy(f, q, dq), e0, 1e-5 * e0) << "case " << i;
  }
}

TEST(Dynamics, HandKinematicsCollectsEveryFinger) {
  std::mt19937_64 rng(35);
  const FingerMatrix q = testing::random_hand_posture(default_hand_model(), rng);
  FingerMatrix dq = FingerMatrix::Random();
  HandKinematics k;
  compute_hand_kinematics(default_hand_model(), q, dq, k);
  for (int f = 0; f < default_hand_model().finger_count(); ++f) {
    const auto fs = static_cast<std::size_t>(f);
    EXPECT_LT((k[fs].tip - fingertip_position(default_hand_model(), f, q.col(f))).norm(), 1e-15);
    EXPECT_LT(
        (k[fs].tip_velocity - fingertip_jacobian(default_hand_model(), f, q.col(f)) * dq.col(f))
            .norm(),
        1e-12);
    EXPECT_LT((k[fs].mass * k[fs].mass_inverse - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  }
  const auto tips = fingertip_positions(default_hand_model(), q);
  EXPECT_LT((tips.col(2) - k[2].tip).norm(), 1e-15);
}

}  // namespace
}  // namespace graspctl
