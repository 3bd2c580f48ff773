#pragma once
// A small test bench for the controller: the hand model's own rigid-body dynamics (per finger
// M(q) ddq + c(q, dq) + friction = tau_cmd + tau_ext), an upright cylinder on a table in the palm
// frame of a top grasp that fingertips touch through a stiff penalty contact, and the joint torque
// sensor of contact_detector.hpp (the previous command plus the contact torque plus seeded
// Gaussian noise). It stands in for the physics only so that the controller's logic can be tested
// against something that pushes back; the product's simulation is sim/.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <random>

#include "controller/contact_detector.hpp"
#include "controller/dynamics.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"
#include "controller/kinematics.hpp"

namespace graspctl::testing {

struct ModelSim {
  const HandModel& model;
  double cycle = 0.001;               // control cycle [s]
  int substeps = 10;                  // integration steps per cycle
  double noise = kTorqueSensorNoise;  // sensor noise sigma [Nm]
  bool coriolis = true;               // false: leave out c(q, dq) (cheaper, for long runs)
  std::mt19937_64 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};

  // the object: an upright cylinder of the expected radius, its axis at palm (x, y), sliding on
  // the table with Coulomb friction (movable) or held in place (fixed)
  bool has_object = false;
  bool movable = true;
  double radius = 0.015;                             // [m]
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // axis in the palm x-y plane [m]
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  double mass = 0.05;                 // [kg]
  double table_friction = 0.4;        // Coulomb coefficient against the table [-]
  double contact_stiffness = 3000.0;  // penalty stiffness of a fingertip on the object [N/m]
  double contact_damping = 5.0;       // [Ns/m]

  HandState state;
  TorqueCommand applied;  // the command being applied until the next one
  FingerMatrix contact_torque = FingerMatrix::Zero();  // tau_ext of the last substep [Nm]

  ModelSim(const HandModel& m, std::uint64_t seed) : model(m), rng(seed) {
    state.finger_count = m.finger_count();
    applied.finger_count = m.finger_count();
  }

  void place_object(const GraspPlan& plan, const Eigen::Vector2d& offset_palm) {
    has_object = true;
    radius = plan.object.radius;
    centre = plan.palm_p_object.head<2>() + offset_palm;
    velocity.setZero();
  }

  // contact forces on every fingertip; the sum of their reactions acts on the object
  Eigen::Vector2d contact_forces(const HandKinematics& k,
                                 std::array<Eigen::Vector3d, kMaxFingers>& f) {
    Eigen::Vector2d on_object = Eigen::Vector2d::Zero();
    for (int i = 0; i < model.finger_count(); ++i) {
      f[static_cast<std::size_t>(i)].setZero();
      if (!has_object) continue;
      const Eigen::Vector2d d = k[static_cast<std::size_t>(i)].tip.head<2>() - centre;
      const double dist = d.norm();
      const double pen = radius + model.fingers()[static_cast<std::size_t>(i)].tip_radius - dist;
      if (pen <= 0.0 || dist < 1e-9) continue;
      const Eigen::Vector2d n = d / dist;
      const double vn = (k[static_cast<std::size_t>(i)].tip_velocity.head<2>() - velocity).dot(n);
      const double fn = std::max(0.0, contact_stiffness * pen - contact_damping * vn);
      f[static_cast<std::size_t>(i)].head<2>() = fn * n;
      on_object -= fn * n;
    }
    return on_object;
  }

  // advances one control cycle with the command applied throughout
  void advance(const TorqueCommand& cmd) {
    applied = cmd;
    const int n = model.finger_count();
    const double h = cycle / substeps;
    for (int sub = 0; sub < substeps; ++sub) {
      HandKinematics k;
      compute_hand_kinematics(model, state.q, state.dq, k);
      std::array<Eigen::Vector3d, kMaxFingers> f{};
      const Eigen::Vector2d on_object = contact_forces(k, f);
      for (int i = 0; i < n; ++i) {
        const auto is = static_cast<std::size_t>(i);
        const FingerModel& fm = model.fingers()[is];
        const Eigen::Vector3d q = state.q.col(i);
        const Eigen::Vector3d dq = state.dq.col(i);
        const Eigen::Vector3d ext = k[is].jacobian.transpose() * f[is];
        contact_torque.col(i) = ext;
        Eigen::Vector3d friction;
        for (int j = 0; j < kDofPerFinger; ++j)
          friction(j) = fm.joints[static_cast<std::size_t>(j)].damping * dq(j);
        const Eigen::Vector3d rhs =
            cmd.tau.col(i) + ext - friction -
            (coriolis ? coriolis_torque(fm, q, dq) : Eigen::Vector3d::Zero());
        const Eigen::Vector3d ddq = k[is].mass.ldlt().solve(rhs);
        // semi-implicit Euler
        state.dq.col(i) += h * ddq;
        state.q.col(i) += h * state.dq.col(i);
      }
      if (has_object && movable) {
        // Coulomb friction with the table: sticks while the push is below mu m g
        const double limit = table_friction * mass * kStandardGravity;
        Eigen::Vector2d force = on_object;
        if (velocity.norm() < 1e-6 && force.norm() <= limit) {
          velocity.setZero();
        } else {
          const Eigen::Vector2d dir = velocity.norm() > 1e-6
                                          ? Eigen::Vector2d(velocity.normalized())
                                          : Eigen::Vector2d(force.normalized());
          force -= limit * dir;
          const Eigen::Vector2d next = velocity + h * force / mass;
          // friction stops the object rather than reversing it
          velocity =
              next.dot(dir) < 0.0 && on_object.norm() <= limit ? Eigen::Vector2d::Zero() : next;
          centre += h * velocity;
        }
      }
    }
    state.time += cycle;
    ++state.sequence;
  }

  // the sensor reading of contact_detector.hpp for the current state
  void measure() {
    for (int i = 0; i < model.finger_count(); ++i)
      for (int j = 0; j < kDofPerFinger; ++j)
        state.tau(j, i) = applied.tau(j, i) + contact_torque(j, i) + noise * gauss(rng);
  }
};

}  // namespace graspctl::testing
