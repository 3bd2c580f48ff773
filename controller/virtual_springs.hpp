#pragma once
//! The spatial virtual spring framework of Section IV: for n fingers, 2n-3 springs between
//! fingertip centres: n-1 grasp springs from the thumb to every other finger (eq. 2-10) and n-2
//! collision springs between adjacent non-thumb fingers that only repel inside l_safe (eq. 15-17).
//!
//! Sign convention of a spring's scalar force (eq. 4, 17): F = -K (l - l_0); negative pulls the two
//! fingertips together, positive pushes them apart. The force on end a is F u and on end b -F u,
//! u = (p_a - p_b) / l, and the joint torques are J_a^T F u and -J_b^T F u (eq. 5-7). The damping
//! force is -d dl/dt along u. Evaluation is noexcept and allocation-free.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>

#include "controller/controller_params.hpp"
#include "controller/dynamics.hpp"
#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! Most springs a hand may have: 2 kMaxFingers - 3.
inline constexpr int kMaxSprings = 2 * kMaxFingers - 3;

enum class SpringKind : std::uint8_t {
  kGrasp = 0,      //!< thumb to finger, pulls towards its rest length (eq. 2, 4)
  kCollision = 1,  //!< adjacent fingers, repels only inside l_safe (eq. 15, 17)
};

//! One spring between the fingertip centres of fingers a and b (hand model indices).
struct SpringSpec {
  SpringKind kind = SpringKind::kGrasp;
  int a = 0;  //!< the thumb for a grasp spring
  int b = 0;
  double rest_length = 0.0;    //!< l_0 for a grasp spring, l_safe for a collision spring [m]
  double stiffness = 0.0;      //!< K [N/m]
  double damping = 0.0;        //!< d in kGiven mode [Ns/m]
  double damping_ratio = 0.0;  //!< xi in kDoubleDiagonalization mode [-]
};

//! What one spring did in one evaluation.
struct SpringReading {
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();  //!< fingertip centre of end a, palm frame [m]
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();  //!< fingertip centre of end b, palm frame [m]
  double length = 0.0;                            //!< |p_a - p_b| [m]
  double length_rate = 0.0;                       //!< dl/dt [m/s]
  double rest_length = 0.0;  //!< rest length in effect (after preload or squeeze) [m]
  double force = 0.0;    //!< eq. (4) / (17): -K (l - l_0), zero for a slack collision spring [N]
  double damping = 0.0;  //!< damping coefficient in effect [Ns/m]
  double damping_force = 0.0;   //!< -d dl/dt [N]
  double projected_mass = 0.0;  //!< m_u of eq. (8) over the ends that are driven [kg]
  double energy = 0.0;          //!< eq. (2) or (15) [J]
  bool engaged = false;         //!< a collision spring inside l_safe, or any grasp spring
  bool driven = false;          //!< its torques were applied to at least one end
};

//! Readings of every spring of a network (kMaxSprings; entries beyond size() are unused).
using SpringReadings = std::array<SpringReading, kMaxSprings>;

//! eq. (2) for a grasp spring, eq. (15) for a collision spring: energy at length l [J].
double spring_energy(const SpringSpec& spring, double length) noexcept;
//! eq. (4) for a grasp spring, eq. (17) for a collision spring: scalar force at length l [N].
double spring_force(const SpringSpec& spring, double length) noexcept;
//! eq. (8) along unit u: m_u = 1 / (u^T (J_a M_a^-1 J_a^T + J_b M_b^-1 J_b^T) u), counting only the
//! ends that are driven (a_driven, b_driven) [kg]; infinite when neither is.
double projected_mass(const FingerKinematics& a, bool a_driven, const FingerKinematics& b,
                      bool b_driven, const Eigen::Vector3d& u) noexcept;
//! eq. (9) in one dimension, double diagonalization: d = 2 xi sqrt(k m_u) [Ns/m].
double double_diagonalization_damping(double stiffness, double projected_mass,
                                      double damping_ratio) noexcept;

//! A fixed set of springs, built at set-up, evaluated every cycle.
class SpringNetwork {
 public:
  SpringNetwork() = default;
  //! The 2n-3 springs of a form: fingers lists the form's finger indices, the thumb first (n >= 2);
  //! rest_lengths the n-1 grasp spring rest lengths [m], thumb to fingers[1..n-1]. Stiffness and
  //! damping come from params. safe_distances, if not empty, gives the n-2 collision springs'
  //! l_safe [m] (fingers[i] to fingers[i+1], i = 1..n-2), each at most params.safe_distance; empty:
  //! params.safe_distance for every one. Throws ConfigError for n outside 2..kMaxFingers, a rest
  //! length that is not positive, a repeated finger, or a wrong count or value of safe_distances.
  SpringNetwork(std::span<const int> fingers, std::span<const double> rest_lengths,
                const ControllerParams& params, std::span<const double> safe_distances = {});

  //! Number of springs: 2n - 3.
  int size() const noexcept { return count_; }
  //! Number of fingers: n.
  int finger_count() const noexcept { return fingers_; }
  const SpringSpec& spring(int i) const noexcept { return springs_[static_cast<std::size_t>(i)]; }
  DampingMode damping_mode() const noexcept { return mode_; }

  //! Evaluates every spring at the fingertips of k and adds the joint torques of the spring forces
  //! and their damping to tau (3 x kMaxFingers) [Nm] (eq. 7, 10, 13, 16).
  //! Grasp springs drive the fingers whose bit is set in grasp_mask (bit f = finger f), collision
  //! springs those in collision_mask; a spring's torque on an end outside the mask is dropped.
  //! rest_offset [m] is subtracted from every grasp spring's rest length (preload, squeeze).
  //! max_damping_step bounds d * cycle / m_u, the damping a sampled loop can realise without
  //! oscillating (1.0 is critical for a one-cycle delay; infinity disables the bound).
  //! Returns V, the network's energy (eq. 12 plus eq. 15) [J]; fills readings.
  double evaluate(const HandKinematics& k, std::uint32_t grasp_mask, std::uint32_t collision_mask,
                  double rest_offset, double cycle_period, double max_damping_step,
                  FingerMatrix& tau, SpringReadings& readings) const noexcept;
  //! The same with the rest length of every grasp spring given: rest_lengths[i] for spring i
  //! (entries of collision springs are ignored) [m] (kMaxSprings).
  double evaluate(const HandKinematics& k, std::uint32_t grasp_mask, std::uint32_t collision_mask,
                  const std::array<double, kMaxSprings>& rest_lengths, double cycle_period,
                  double max_damping_step, FingerMatrix& tau,
                  SpringReadings& readings) const noexcept;
  //! V at the fingertips of k with grasp rest lengths reduced by rest_offset [J].
  double energy(const HandKinematics& k, double rest_offset = 0.0) const noexcept;

 private:
  std::array<SpringSpec, kMaxSprings> springs_{};
  int count_ = 0;
  int fingers_ = 0;
  DampingMode mode_ = DampingMode::kDoubleDiagonalization;
};

//! Bit mask with the bits of every finger in fingers set.
std::uint32_t finger_mask(std::span<const int> fingers) noexcept;

}  // namespace graspctl
