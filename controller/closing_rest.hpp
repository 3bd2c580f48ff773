#pragma once
//! When a closing has come to rest: every finger of the form has made its contact or given up by
//! its documented timeout (the controller's Diagnostics::undecided is 0: no finger is still being
//! drawn towards the object or still short of its trajectory's end), and every finger of the form
//! has moved slower than a joint speed for a while, from the hand's own measurements (what a real
//! hand reports). A trial script lifts (or hands the grasp to the operator) then, instead of
//! waiting out its closing timeout with fingers that no longer move; never while a finger is
//! still on its way, which would lift the object out of a grasp not yet made.

#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! The rest test's parameters.
struct ClosingRestParams {
  double speed = 0.02;    //!< every joint of the form slower than this [rad/s]
  double duration = 0.3;  //!< for this long [s]; 0 turns the test off
  double earliest = 0.3;  //!< and not before this long after the closing began [s]
};

//! Watches a closing cycle by cycle. Allocates nothing.
class ClosingRest {
 public:
  ClosingRest(const GraspPlan& plan, const ClosingRestParams& params) noexcept
      : plan_(plan), params_(params) {}
  //! One cycle of the closing, since_close seconds after it began, with the controller's
  //! diagnostics of that cycle; true once it is at rest.
  bool update(const HandState& measured, const Diagnostics& diagnostics, double since_close,
              double dt) noexcept;

 private:
  const GraspPlan& plan_;
  ClosingRestParams params_;
  double still_for_ = 0.0;
};

}  // namespace graspctl
