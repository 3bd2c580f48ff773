#pragma once
//! The disturbance tests after a trial's hold (protocol/disturbance.hpp, docs/quality.md), as
//! what they apply to the object and how they judge it, cycle by cycle. The trial runs the
//! cycles; these only say what force acts and when the test is over.

#include <Eigen/Geometry>

#include "protocol/disturbance.hpp"

namespace graspctl::sim {

//! One pull along a direction: a force ramp from zero to its peak on the object's centre of mass,
//! until the object has moved relative to the palm or the ramp has ended.
class PullTest {
 public:
  //! peak: the ramp's end force [N]; ramp: its duration [s]; held_com: the object's centre of mass
  //! in the palm frame when the test starts [m]
  PullTest(const Eigen::Vector3d& direction, double peak, double ramp, double threshold,
           const Eigen::Vector3d& held_com) noexcept;

  //! the force at since seconds into the test [N]
  Eigen::Vector3d force(double since) const noexcept;
  //! after a cycle that applied force(since), with the object's centre of mass in the palm frame
  //! now: true once the test is over
  bool update(double since, const Eigen::Vector3d& com_in_palm) noexcept;
  //! the largest force held before the object moved (the peak when it never did) [N]
  double held_force() const noexcept { return held_; }
  bool moved() const noexcept { return moved_; }

 private:
  Eigen::Vector3d direction_;
  double peak_;
  double ramp_;
  double threshold_;
  Eigen::Vector3d held_com_;
  double held_ = 0.0;
  bool moved_ = false;
};

//! What the object's state must be after a bump for the grasp to have recovered.
struct BumpState {
  bool thumb_holds = false;  //!< the thumb touches the object
  int fingers_holding = 0;   //!< the form's other fingers that touch it
  bool on_table = false;     //!< it touches the table
  double tilt = 0.0;         //!< it turned this much relative to the palm since the bump [rad]
  double speed = 0.0;        //!< its centre of mass's speed [m/s]
};

//! A bump: a horizontal push across the closing direction, for a short time, at a point on the
//! object's side, then a wait.
class BumpTest {
 public:
  //! force: the push [N]; radius: the object's, where its side is from its axis [m]
  BumpTest(double force, double push, double recover, double radius) noexcept;
  Eigen::Vector3d force(double since) const noexcept;
  //! where the push acts, from the object's centre of mass, in the world [m]
  Eigen::Vector3d point() const noexcept { return point_; }
  bool over(double since) const noexcept { return since >= push_ + recover_ - 1e-9; }
  //! recovered: held by the thumb and another finger, off the table, turned at most max_tilt and
  //! nearly at rest
  static bool recovered(const BumpState& end, double max_tilt) noexcept;

 private:
  double force_;
  double push_;
  double recover_;
  Eigen::Vector3d point_;
};

}  // namespace graspctl::sim
