#pragma once
//! What a hand reports every cycle and what it is commanded: fixed-size, so that a control cycle
//! never allocates.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "controller/hand_model.hpp"

namespace graspctl {

//! One value per actuated joint of every finger: column f is finger f, rows are abduction, base
//! flexion, medial flexion. (3 x kMaxFingers); columns beyond the hand's finger count are unused.
using FingerMatrix = Eigen::Matrix<double, kDofPerFinger, kMaxFingers>;

//! The measured state of the hand, as a real hand reports it: nothing about contacts or objects.
struct HandState {
  double time = 0.0;                        //!< time of the measurement [s]
  std::uint32_t sequence = 0;               //!< measurement counter, increments every cycle
  int finger_count = 0;                     //!< fingers in use (columns of the matrices)
  FingerMatrix q = FingerMatrix::Zero();    //!< measured joint positions [rad]
  FingerMatrix dq = FingerMatrix::Zero();   //!< measured joint velocities [rad/s]
  FingerMatrix tau = FingerMatrix::Zero();  //!< joint torque sensor readings [Nm]
};

//! A joint torque command for every actuated joint, applied until the next command.
struct TorqueCommand {
  double time = 0.0;                        //!< time the command was computed for [s]
  std::uint32_t sequence = 0;               //!< command counter
  int finger_count = 0;                     //!< fingers in use
  FingerMatrix tau = FingerMatrix::Zero();  //!< commanded joint torques [Nm]
  bool enabled = true;                      //!< false: motors off (limp), tau is ignored
};

//! Clamps every commanded torque to its joint's torque limit; returns how many were clamped.
int clamp_to_limits(const HandModel& model, TorqueCommand& cmd) noexcept;

//! True when every entry of every used column is finite.
bool all_finite(const HandState& state) noexcept;

}  // namespace graspctl
