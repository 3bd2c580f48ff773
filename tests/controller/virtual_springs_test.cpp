// The spatial virtual spring framework: the spring laws with the paper's numbers, the 2n-3
// springs, the torques as the exact gradient of V, double diagonalization, and passivity of the
// spring network with its damping on the hand model's own dynamics.
#include "controller/virtual_springs.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <limits>
#include <random>
#include <vector>

#include "controller/dynamics.hpp"
#include "controller/errors.hpp"
#include "controller/kinematics.hpp"
#include "protocol/data_files.hpp"
#include "tests/controller/property.hpp"

namespace graspctl {
namespace {

using testing::property_cases;
using testing::random_hand_posture;

constexpr double kInf = std::numeric_limits<double>::infinity();

HandKinematics kinematics(const FingerMatrix& q, const FingerMatrix& dq) {
  HandKinematics k;
  compute_hand_kinematics(default_hand_model(), q, dq, k);
  return k;
}

std::vector<int> form_fingers(int n) {
  const FingerForm& form = default_hand_model().form(n);
  return form.fingers;
}

SpringNetwork network(int n, const ControllerParams& p, double rest = 0.05) {
  const std::vector<int> f = form_fingers(n);
  const std::vector<double> rest_lengths(static_cast<std::size_t>(n - 1), rest);
  return SpringNetwork(f, rest_lengths, p);
}

constexpr std::uint32_t kAll = 0x1f;

TEST(VirtualSprings, GraspSpringFollowsEquation4WithThePapersNumbers) {
  SpringSpec s{SpringKind::kGrasp, 0, 1, 0.05, 220.0, 100.0, 0.7};
  // eq. (4): F = -K (l - l0); stretched 20 mm pulls with 4.4 N, compressed 10 mm pushes 2.2 N
  EXPECT_DOUBLE_EQ(spring_force(s, 0.07), -220.0 * 0.02);
  EXPECT_NEAR(spring_force(s, 0.07), -4.4, 1e-12);
  EXPECT_NEAR(spring_force(s, 0.04), 2.2, 1e-12);
  EXPECT_DOUBLE_EQ(spring_force(s, 0.05), 0.0);
  // eq. (2): V = 1/2 K (l - l0)^2
  EXPECT_NEAR(spring_energy(s, 0.07), 0.5 * 220.0 * 0.02 * 0.02, 1e-15);
  // the force rises steadily with the distance (Fig. 3)
  double last = std::numeric_limits<double>::infinity();
  for (double l = 0.0; l < 0.15; l += 0.001) {
    EXPECT_LT(spring_force(s, l), last);
    last = spring_force(s, l);
  }
}

TEST(VirtualSprings, GraspSpringTorquesPullTheFingertipsTogetherThroughTheJacobians) {
  ControllerParams p;
  const SpringNetwork net = network(2, p);
  std::mt19937_64 rng(3);
  const FingerMatrix q = random_hand_posture(default_hand_model(), rng);
  const HandKinematics k = kinematics(q, FingerMatrix::Zero());
  FingerMatrix tau = FingerMatrix::Zero();
  SpringReadings r;
  net.evaluate(k, kAll, kAll, 0.0, p.cycle_period, kInf, tau, r);
  const int a = default_hand_model().thumb();
  const int b = default_hand_model().finger_index("index");
  const Eigen::Vector3d d = k[static_cast<std::size_t>(a)].tip - k[static_cast<std::size_t>(b)].tip;
  const double l = d.norm();
  const Eigen::Vector3d force_on_a = -220.0 * (l - 0.05) * d / l;
  EXPECT_NEAR(r[0].length, l, 1e-15);
  EXPECT_NEAR(r[0].force, -220.0 * (l - 0.05), 1e-12);
  EXPECT_LT((tau.col(a) - k[static_cast<std::size_t>(a)].jacobian.transpose() * force_on_a).norm(),
            1e-12);
  EXPECT_LT((tau.col(b) + k[static_cast<std::size_t>(b)].jacobian.transpose() * force_on_a).norm(),
            1e-12);
  // a spring drives only the ends in its mask
  FingerMatrix only_b = FingerMatrix::Zero();
  net.evaluate(k, 1u << b, 0, 0.0, p.cycle_period, kInf, only_b, r);
  EXPECT_EQ(only_b.col(a).norm(), 0.0);
  EXPECT_LT((only_b.col(b) - tau.col(b)).norm(), 1e-12);
}

TEST(VirtualSprings, CollisionSpringIsExactlyZeroAboveSafeDistanceAndRepelsBelow) {
  SpringSpec s{SpringKind::kCollision, 1, 2, 0.03, 160.0, 80.0, 0.7};
  for (double l = 0.0301; l < 0.2; l += 0.0007) {
    EXPECT_EQ(spring_force(s, l), 0.0);
    EXPECT_EQ(spring_energy(s, l), 0.0);
  }
  // eq. (17): repulsive, rising as the fingers come closer (Fig. 4)
  double last = 0.0;
  for (double l = 0.0299; l > 0.0; l -= 0.0007) {
    EXPECT_GT(spring_force(s, l), last);
    last = spring_force(s, l);
  }
  EXPECT_NEAR(spring_force(s, 0.02), 160.0 * 0.01, 1e-12);
  EXPECT_NEAR(spring_energy(s, 0.02), 0.5 * 160.0 * 1e-4, 1e-15);

  // in a network: above l_safe no torque and no damping at all, even while moving
  ControllerParams p;
  p.damping_mode = DampingMode::kGiven;
  const SpringNetwork net = network(3, p, 0.05);
  ASSERT_EQ(net.spring(2).kind, SpringKind::kCollision);
  const int i1 = net.spring(2).a;
  const int i2 = net.spring(2).b;
  std::mt19937_64 rng(5);
  int inside = 0;
  int outside = 0;
  for (int c = 0; c < property_cases(2000); ++c) {
    const FingerMatrix q = random_hand_posture(default_hand_model(), rng);
    const FingerMatrix dq = FingerMatrix::Random();
    const HandKinematics k = kinematics(q, dq);
    FingerMatrix tau = FingerMatrix::Zero();
    SpringReadings r;
    net.evaluate(k, 0, kAll, 0.0, p.cycle_period, kInf, tau, r);
    const double l =
        (k[static_cast<std::size_t>(i1)].tip - k[static_cast<std::size_t>(i2)].tip).norm();
    if (l > 0.03) {
      ++outside;
      ASSERT_EQ(tau.col(i1).norm() + tau.col(i2).norm(), 0.0);
      ASSERT_EQ(r[2].force, 0.0);
      ASSERT_EQ(r[2].damping_force, 0.0);
      ASSERT_FALSE(r[2].engaged);
    } else {
      ++inside;
      ASSERT_GT(r[2].force, 0.0);
      // the static torques accelerate the fingertips apart
      const Eigen::Vector3d u =
          (k[static_cast<std::size_t>(i1)].tip - k[static_cast<std::size_t>(i2)].tip) / l;
      FingerMatrix stat = FingerMatrix::Zero();
      net.evaluate(kinematics(q, FingerMatrix::Zero()), 0, kAll, 0.0, p.cycle_period, kInf, stat,
                   r);
      const auto& k1 = k[static_cast<std::size_t>(i1)];
      const auto& k2 = k[static_cast<std::size_t>(i2)];
      const double apart = u.dot(k1.jacobian * k1.mass_inverse * stat.col(i1) -
                                 k2.jacobian * k2.mass_inverse * stat.col(i2));
      ASSERT_GT(apart, 0.0);
    }
  }
  EXPECT_GT(inside, 10);
  EXPECT_GT(outside, 10);
}

TEST(VirtualSprings, TwoNMinusThreeSpringsForTwoThreeAndFiveFingers) {
  ControllerParams p;
  for (int n : {2, 3, 5}) {
    const SpringNetwork net = network(n, p);
    const std::vector<int> f = form_fingers(n);
    ASSERT_EQ(net.size(), 2 * n - 3) << n;
    ASSERT_EQ(net.finger_count(), n);
    int grasp = 0;
    int collision = 0;
    for (int i = 0; i < net.size(); ++i) {
      const SpringSpec& s = net.spring(i);
      if (s.kind == SpringKind::kGrasp) {
        // thumb to every other finger, with the paper's 220 N/m
        EXPECT_EQ(s.a, default_hand_model().thumb());
        EXPECT_EQ(s.b, f[static_cast<std::size_t>(1 + grasp)]);
        EXPECT_EQ(s.stiffness, 220.0);
        EXPECT_EQ(s.rest_length, 0.05);
        ++grasp;
      } else {
        // adjacent non-thumb fingers, 160 N/m and l_safe = 0.03 m
        EXPECT_EQ(s.a, f[static_cast<std::size_t>(1 + collision)]);
        EXPECT_EQ(s.b, f[static_cast<std::size_t>(2 + collision)]);
        EXPECT_EQ(s.stiffness, 160.0);
        EXPECT_EQ(s.rest_length, 0.03);
        ++collision;
      }
    }
    EXPECT_EQ(grasp, n - 1);
    EXPECT_EQ(collision, n - 2);
  }
}

TEST(VirtualSprings, MalformedNetworksAreRefused) {
  ControllerParams p;
  const std::vector<int> one{0};
  const std::vector<double> none;
  EXPECT_THROW(SpringNetwork(one, none, p), ConfigError);
  const std::vector<int> two{0, 1};
  const std::vector<double> wrong{0.05, 0.05};
  EXPECT_THROW(SpringNetwork(two, wrong, p), ConfigError);
  const std::vector<double> negative{-0.05};
  EXPECT_THROW(SpringNetwork(two, negative, p), ConfigError);
  const std::vector<int> twice{0, 1, 1};
  const std::vector<double> rest2{0.05, 0.05};
  EXPECT_THROW(SpringNetwork(twice, rest2, p), ConfigError);
  const std::vector<int> six{0, 1, 2, 3, 4, 5};
  const std::vector<double> rest5(5, 0.05);
  EXPECT_THROW(SpringNetwork(six, rest5, p), ConfigError);
  // per-spring l_safe: one per collision spring, positive, at most safe_distance
  const std::vector<int> four{0, 1, 2, 3};
  const std::vector<double> rest3(3, 0.05);
  const std::vector<double> safe_ok{0.02, p.safe_distance};
  const SpringNetwork net(four, rest3, p, safe_ok);
  EXPECT_EQ(net.spring(3).rest_length, 0.02);
  EXPECT_EQ(net.spring(4).rest_length, p.safe_distance);
  EXPECT_EQ(spring_force(net.spring(3), 0.025), 0.0);
  EXPECT_GT(spring_force(net.spring(3), 0.015), 0.0);
  const std::vector<double> safe_one{0.02};
  EXPECT_THROW(SpringNetwork(four, rest3, p, safe_one), ConfigError);
  const std::vector<double> safe_big{0.02, p.safe_distance + 0.001};
  EXPECT_THROW(SpringNetwork(four, rest3, p, safe_big), ConfigError);
  const std::vector<double> safe_zero{0.0, 0.02};
  EXPECT_THROW(SpringNetwork(four, rest3, p, safe_zero), ConfigError);
}

// property: the network's joint torques are exactly -dV/dtheta (eq. 5-7, 12, 16)
TEST(VirtualSprings, TorquesAreTheNegativeEnergyGradient) {
  ControllerParams p;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> rest(0.02, 0.12);
  const double h = 1e-7;
  int engaged_collisions = 0;
  const int cases = property_cases(3000);
  for (int c = 0; c < cases; ++c) {
    const int n = (c % 3 == 0) ? 2 : (c % 3 == 1 ? 3 : 5);
    const std::vector<int> f = form_fingers(n);
    std::vector<double> rl(static_cast<std::size_t>(n - 1));
    for (double& l : rl)
      l = rest(rng);
    const SpringNetwork net(f, rl, p);
    const FingerMatrix q = random_hand_posture(default_hand_model(), rng);
    const HandKinematics k = kinematics(q, FingerMatrix::Zero());
    FingerMatrix tau = FingerMatrix::Zero();
    SpringReadings r;
    const double v = net.evaluate(k, kAll, kAll, 0.0, p.cycle_period, kInf, tau, r);
    ASSERT_NEAR(v, net.energy(k), 1e-15);
    for (int i = 0; i < net.size(); ++i)
      if (net.spring(i).kind == SpringKind::kCollision && r[static_cast<std::size_t>(i)].engaged)
        ++engaged_collisions;
    for (int fi : f) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        FingerMatrix qp = q, qm = q;
        qp(j, fi) += h;
        qm(j, fi) -= h;
        const double dv = (net.energy(kinematics(qp, FingerMatrix::Zero())) -
                           net.energy(kinematics(qm, FingerMatrix::Zero()))) /
                          (2 * h);
        ASSERT_NEAR(tau(j, fi), -dv, 1e-6 * (1.0 + std::abs(dv))) << "case " << c;
      }
    }
  }
  // the collision springs were exercised inside l_safe too
  EXPECT_GT(engaged_collisions, cases / 20);
}

// eq. (9): the general double diagonalization along one spring equals 2 xi sqrt(k m_u)
TEST(VirtualSprings, DoubleDiagonalizationMatchesTheOneDimensionalClosedForm) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> xi_d(0.1, 1.5);
  std::uniform_real_distribution<double> k_d(50.0, 500.0);
  for (int c = 0; c < property_cases(2000); ++c) {
    const FingerMatrix q = random_hand_posture(default_hand_model(), rng);
    const HandKinematics k = kinematics(q, FingerMatrix::Zero());
    const auto& a = k[0];
    const auto& b = k[1];
    const Eigen::Vector3d u = (a.tip - b.tip).normalized();
    const double xi = xi_d(rng);
    const double stiffness = k_d(rng);
    // task-space inertia of the fingertip difference: Lambda^-1 = J_a M_a^-1 J_a^T + J_b ...
    const Eigen::Matrix3d lambda_inv = a.jacobian * a.mass_inverse * a.jacobian.transpose() +
                                       b.jacobian * b.mass_inverse * b.jacobian.transpose();
    const Eigen::Matrix3d lambda = lambda_inv.inverse();
    const Eigen::Matrix3d stiff = stiffness * u * u.transpose();
    // K v = mu Lambda v with V^T Lambda V = I; A = V^-T: Lambda = A A^T, K = A diag(mu) A^T
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> es(stiff, lambda);
    const Eigen::Matrix3d a_mat = es.eigenvectors().transpose().inverse();
    Eigen::Vector3d d0;
    for (int i = 0; i < 3; ++i)
      d0(i) = 2.0 * xi * std::sqrt(std::max(0.0, es.eigenvalues()(i)));
    const Eigen::Matrix3d damping = a_mat * d0.asDiagonal() * a_mat.transpose();
    const double m_u = projected_mass(a, true, b, true, u);
    ASSERT_NEAR(m_u, 1.0 / u.dot(lambda_inv * u), 1e-12);
    const double closed = double_diagonalization_damping(stiffness, m_u, xi);
    ASSERT_NEAR(u.dot(damping * u), closed, 1e-6 * closed) << "case " << c;
    // and the damping acts along the spring only
    ASSERT_LT((damping * u - closed * u).norm(), 1e-6 * closed);
  }
  EXPECT_DOUBLE_EQ(double_diagonalization_damping(220.0, 0.01, 0.7), 2.0 * 0.7 * std::sqrt(2.2));
}

TEST(VirtualSprings, DampingOpposesTheSpringsRateAndIsBoundedForTheSampledLoop) {
  ControllerParams p;
  p.damping_mode = DampingMode::kGiven;  // the paper's 100 Ns/m
  const SpringNetwork net = network(2, p);
  std::mt19937_64 rng(12);
  const FingerMatrix q = random_hand_posture(default_hand_model(), rng);
  const FingerMatrix dq = FingerMatrix::Random();
  const HandKinematics k = kinematics(q, dq);
  FingerMatrix tau = FingerMatrix::Zero();
  SpringReadings r;
  net.evaluate(k, kAll, kAll, 0.0, p.cycle_period, kInf, tau, r);
  EXPECT_EQ(r[0].damping, 100.0);
  EXPECT_NEAR(r[0].damping_force, -100.0 * r[0].length_rate, 1e-12);
  // bounded at m_u / cycle when the sampled loop could not realise it
  net.evaluate(k, kAll, kAll, 0.0, p.cycle_period, 1.0, tau, r);
  EXPECT_NEAR(r[0].damping, std::min(100.0, r[0].projected_mass / p.cycle_period), 1e-12);
  EXPECT_LT(r[0].damping, 100.0);
}

// total energy: kinetic energy of every finger plus V
double total_energy(const SpringNetwork& net, const FingerMatrix& q, const FingerMatrix& dq) {
  double e = net.energy(kinematics(q, dq));
  for (int f = 0; f < default_hand_model().finger_count(); ++f)
    e += kinetic_energy(default_hand_model().fingers()[static_cast<std::size_t>(f)], q.col(f),
                        dq.col(f));
  return e;
}

// joint accelerations of the hand under the spring network and the joints' own friction only
FingerMatrix accelerations(const SpringNetwork& net, const ControllerParams& p,
                           const FingerMatrix& q, const FingerMatrix& dq) {
  const HandKinematics k = kinematics(q, dq);
  FingerMatrix tau = FingerMatrix::Zero();
  SpringReadings r;
  net.evaluate(k, kAll, kAll, 0.0, p.cycle_period, kInf, tau, r);
  FingerMatrix ddq = FingerMatrix::Zero();
  for (int f = 0; f < default_hand_model().finger_count(); ++f) {
    const FingerModel& fm = default_hand_model().fingers()[static_cast<std::size_t>(f)];
    Eigen::Vector3d friction;
    for (int j = 0; j < kDofPerFinger; ++j)
      friction(j) = fm.joints[static_cast<std::size_t>(j)].damping * dq(j, f);
    const Eigen::Vector3d rhs = tau.col(f) - friction - coriolis_torque(fm, q.col(f), dq.col(f));
    ddq.col(f) = k[static_cast<std::size_t>(f)].mass.ldlt().solve(rhs);
  }
  return ddq;
}

// property (passivity, eq. 3): with only the springs and their damping acting, the total energy
// of the hand never rises, from many seeded random starts and in both damping modes
TEST(VirtualSprings, EnergyNeverRisesUnderTheSpringNetworkAndDamping) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> rest(0.03, 0.1);
  std::normal_distribution<double> speed(0.0, 1.0);
  const double dt = 5e-5;
  const int steps = 2000;
  for (int c = 0; c < property_cases(16); ++c) {
    ControllerParams p;
    p.damping_mode = c % 2 == 0 ? DampingMode::kDoubleDiagonalization : DampingMode::kGiven;
    // given dampings a tenth of the paper's keep the integration non-stiff at this step; the
    // property does not depend on the value
    p.grasp_damping = 10.0;
    p.collision_damping = 8.0;
    const int n = c % 3 == 0 ? 2 : (c % 3 == 1 ? 3 : 5);
    std::vector<double> rl(static_cast<std::size_t>(n - 1));
    for (double& l : rl)
      l = rest(rng);
    const SpringNetwork net(form_fingers(n), rl, p);
    FingerMatrix q = random_hand_posture(default_hand_model(), rng);
    FingerMatrix dq = FingerMatrix::Zero();
    for (int f = 0; f < default_hand_model().finger_count(); ++f)
      for (int j = 0; j < kDofPerFinger; ++j)
        dq(j, f) = speed(rng);
    double e = total_energy(net, q, dq);
    const double e0 = e;
    for (int s = 0; s < steps; ++s) {
      // classical Runge-Kutta on (q, dq)
      const FingerMatrix a1 = accelerations(net, p, q, dq);
      const FingerMatrix v2 = dq + 0.5 * dt * a1;
      const FingerMatrix a2 = accelerations(net, p, q + 0.5 * dt * dq, v2);
      const FingerMatrix v3 = dq + 0.5 * dt * a2;
      const FingerMatrix a3 = accelerations(net, p, q + 0.5 * dt * v2, v3);
      const FingerMatrix v4 = dq + dt * a3;
      const FingerMatrix a4 = accelerations(net, p, q + dt * v3, v4);
      q += dt / 6 * (dq + 2 * v2 + 2 * v3 + v4);
      dq += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      const double next = total_energy(net, q, dq);
      ASSERT_LE(next, e + 1e-9 * e0) << "case " << c << " step " << s;
      e = next;
    }
    // and it dissipates
    EXPECT_LT(e, e0) << "case " << c;
  }
}

}  // namespace
}  // namespace graspctl
