#include "controller/virtual_springs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

// below this length a spring's direction is undefined; it is taken along the palm's x axis
constexpr double kMinLength = 1e-9;
// grasp rest lengths never shrink below this, however large the squeeze [m]
constexpr double kMinRestLength = 1e-3;

bool has(std::uint32_t mask, int f) noexcept {
  return ((mask >> f) & 1u) != 0;
}

}  // namespace

double spring_energy(const SpringSpec& s, double length) noexcept {
  const double e = length - s.rest_length;
  // eq. (15): a collision spring stores energy only inside l_safe
  if (s.kind == SpringKind::kCollision && length > s.rest_length) return 0.0;
  // eq. (2)
  return 0.5 * s.stiffness * e * e;
}

double spring_force(const SpringSpec& s, double length) noexcept {
  // eq. (17): repulsive only inside l_safe, exactly zero above it
  if (s.kind == SpringKind::kCollision && length > s.rest_length) return 0.0;
  // eq. (4)
  return -s.stiffness * (length - s.rest_length);
}

double projected_mass(const FingerKinematics& a, bool a_driven, const FingerKinematics& b,
                      bool b_driven, const Eigen::Vector3d& u) noexcept {
  // eq. (8) with J_1i = u^T [J_a, -J_b]: the block-diagonal inverse mass splits into both ends
  double inv = 0.0;
  if (a_driven) {
    const Eigen::Vector3d ja = a.jacobian.transpose() * u;
    inv += ja.dot(a.mass_inverse * ja);
  }
  if (b_driven) {
    const Eigen::Vector3d jb = b.jacobian.transpose() * u;
    inv += jb.dot(b.mass_inverse * jb);
  }
  return inv > 0.0 ? 1.0 / inv : std::numeric_limits<double>::infinity();
}

double double_diagonalization_damping(double stiffness, double m_u, double xi) noexcept {
  // eq. (9): with M = A A^T and K = A K0 A^T, D = A diag(2 xi sqrt(k0)) A^T; along one direction
  // this is 2 xi sqrt(k m_u)
  return 2.0 * xi * std::sqrt(stiffness * m_u);
}

std::uint32_t finger_mask(std::span<const int> fingers) noexcept {
  std::uint32_t m = 0;
  for (int f : fingers)
    if (f >= 0 && f < 32) m |= 1u << f;
  return m;
}

SpringNetwork::SpringNetwork(std::span<const int> fingers, std::span<const double> rest_lengths,
                             const ControllerParams& params, std::span<const double> safe_distances)
    : mode_(params.damping_mode) {
  const int n = static_cast<int>(fingers.size());
  if (n < 2 || n > kMaxFingers)
    throw ConfigError(
        fmt::format("spring network: expected 2 to {} fingers, found {}", kMaxFingers, n));
  if (static_cast<int>(rest_lengths.size()) != n - 1)
    throw ConfigError(fmt::format("spring network: expected {} rest lengths, found {}", n - 1,
                                  rest_lengths.size()));
  for (int i = 0; i < n; ++i) {
    if (fingers[static_cast<std::size_t>(i)] < 0 ||
        fingers[static_cast<std::size_t>(i)] >= kMaxFingers)
      throw ConfigError(fmt::format("spring network: finger index {} is out of range",
                                    fingers[static_cast<std::size_t>(i)]));
    for (int j = 0; j < i; ++j)
      if (fingers[static_cast<std::size_t>(i)] == fingers[static_cast<std::size_t>(j)])
        throw ConfigError(fmt::format("spring network: finger {} is listed twice",
                                      fingers[static_cast<std::size_t>(i)]));
  }
  for (double l : rest_lengths)
    if (!(l > 0.0) || !std::isfinite(l))
      throw ConfigError(
          fmt::format("spring network: a rest length must be a positive length, found {}", l));
  if (!safe_distances.empty()) {
    if (static_cast<int>(safe_distances.size()) != n - 2)
      throw ConfigError(fmt::format("spring network: expected {} safe distances, found {}", n - 2,
                                    safe_distances.size()));
    for (double l : safe_distances)
      if (!(l > 0.0 && l <= params.safe_distance))
        throw ConfigError(
            fmt::format("spring network: a safe distance must be in (0, {}] m, found {}",
                        params.safe_distance, l));
  }
  fingers_ = n;
  // n - 1 grasp springs: thumb to every other finger (eq. 2, 12)
  for (int i = 1; i < n; ++i) {
    springs_[static_cast<std::size_t>(count_++)] =
        SpringSpec{SpringKind::kGrasp,
                   fingers[0],
                   fingers[static_cast<std::size_t>(i)],
                   rest_lengths[static_cast<std::size_t>(i - 1)],
                   params.grasp_stiffness,
                   params.grasp_damping,
                   params.grasp_damping_ratio};
  }
  // n - 2 collision springs between adjacent non-thumb fingers (eq. 15)
  for (int i = 1; i + 1 < n; ++i) {
    springs_[static_cast<std::size_t>(count_++)] =
        SpringSpec{SpringKind::kCollision,
                   fingers[static_cast<std::size_t>(i)],
                   fingers[static_cast<std::size_t>(i) + 1],
                   safe_distances.empty() ? params.safe_distance
                                          : safe_distances[static_cast<std::size_t>(i) - 1],
                   params.collision_stiffness,
                   params.collision_damping,
                   params.collision_damping_ratio};
  }
}

double SpringNetwork::evaluate(const HandKinematics& k, std::uint32_t grasp_mask,
                               std::uint32_t collision_mask, double rest_offset,
                               double cycle_period, double max_damping_step, FingerMatrix& tau,
                               SpringReadings& readings) const noexcept {
  std::array<double, kMaxSprings> rest{};
  for (int i = 0; i < count_; ++i)
    rest[static_cast<std::size_t>(i)] =
        springs_[static_cast<std::size_t>(i)].rest_length - rest_offset;
  return evaluate(k, grasp_mask, collision_mask, rest, cycle_period, max_damping_step, tau,
                  readings);
}

double SpringNetwork::evaluate(const HandKinematics& k, std::uint32_t grasp_mask,
                               std::uint32_t collision_mask,
                               const std::array<double, kMaxSprings>& rest_lengths,
                               double cycle_period, double max_damping_step, FingerMatrix& tau,
                               SpringReadings& readings) const noexcept {
  double v = 0.0;
  for (int i = 0; i < count_; ++i) {
    SpringSpec s = springs_[static_cast<std::size_t>(i)];
    SpringReading& r = readings[static_cast<std::size_t>(i)];
    const FingerKinematics& ka = k[static_cast<std::size_t>(s.a)];
    const FingerKinematics& kb = k[static_cast<std::size_t>(s.b)];
    const std::uint32_t mask = s.kind == SpringKind::kGrasp ? grasp_mask : collision_mask;
    const bool a_driven = has(mask, s.a);
    const bool b_driven = has(mask, s.b);
    if (s.kind == SpringKind::kGrasp)
      s.rest_length = std::max(rest_lengths[static_cast<std::size_t>(i)], kMinRestLength);

    const Eigen::Vector3d d = ka.tip - kb.tip;
    const double l = d.norm();
    const Eigen::Vector3d u = l > kMinLength ? Eigen::Vector3d(d / l) : Eigen::Vector3d::UnitX();
    r.p_a = ka.tip;
    r.p_b = kb.tip;
    r.length = l;
    r.length_rate = u.dot(ka.tip_velocity - kb.tip_velocity);
    r.rest_length = s.rest_length;
    r.force = spring_force(s, l);
    r.energy = spring_energy(s, l);
    r.engaged = s.kind == SpringKind::kGrasp || l <= s.rest_length;
    r.driven = (a_driven || b_driven) && r.engaged;
    r.projected_mass = projected_mass(ka, a_driven, kb, b_driven, u);

    // damping along the spring (eq. 8-10, 16); a slack collision spring does not damp either
    double damping = 0.0;
    if (r.driven) {
      damping = mode_ == DampingMode::kGiven ? s.damping
                                             : double_diagonalization_damping(
                                                   s.stiffness, r.projected_mass, s.damping_ratio);
      // a sampled loop cannot realise a damping whose time constant m_u / d is shorter than
      // about one cycle: it would oscillate; bound it there
      if (std::isfinite(max_damping_step) && std::isfinite(r.projected_mass))
        damping = std::min(damping, max_damping_step * r.projected_mass / cycle_period);
    }
    r.damping = damping;
    r.damping_force = -damping * r.length_rate;
    v += r.energy;

    // eq. (5)-(7), (10), (13), (16): the force F u on end a and -F u on end b (eq. 6's
    // [I, -I]), through their Jacobians, with the damping force along the spring
    if (r.driven) {
      const Eigen::Vector3d f = (r.force + r.damping_force) * u;
      if (a_driven) tau.col(s.a).noalias() += ka.jacobian.transpose() * f;
      if (b_driven) tau.col(s.b).noalias() -= kb.jacobian.transpose() * f;
    }
  }
  return v;
}

double SpringNetwork::energy(const HandKinematics& k, double rest_offset) const noexcept {
  double v = 0.0;
  for (int i = 0; i < count_; ++i) {
    SpringSpec s = springs_[static_cast<std::size_t>(i)];
    if (s.kind == SpringKind::kGrasp)
      s.rest_length = std::max(s.rest_length - rest_offset, kMinRestLength);
    v += spring_energy(
        s, (k[static_cast<std::size_t>(s.a)].tip - k[static_cast<std::size_t>(s.b)].tip).norm());
  }
  return v;
}

}  // namespace graspctl
