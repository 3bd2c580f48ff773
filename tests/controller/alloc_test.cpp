// A control cycle allocates nothing: every allocation of the process is counted through a
// replaced global operator new, and none may happen inside GraspController::step() in any phase,
// for either strategy and every finger form.
#include <gtest/gtest.h>

#include "controller/grasp_controller.hpp"
#include "protocol/data_files.hpp"
#include "tests/controller/model_sim.hpp"
#include "tests/support/allocation_counter.hpp"

namespace graspctl {
namespace {

TEST(ControlCycle, NeverAllocates) {
  const HandModel& hand = default_hand_model();
  // the counter itself works
  const long before_probe = test::allocations();
  // a direct call: unlike a new-expression, the compiler may not leave it out
  void* volatile probe = ::operator new(16);
  ::operator delete(probe);
  ASSERT_EQ(test::allocations(), before_probe + 1);

  for (int form : {2, 3, 5}) {
    const ExpectedObject object =
        form == 5 ? ExpectedObject{0.025, 0.22, 0.13} : ExpectedObject{0.015, 0.11, 0.02};
    const GraspPlan plan = plan_grasp(hand, form, Approach::kTop, object);
    for (Strategy strategy : {Strategy::kAdaptive, Strategy::kNonAdaptive}) {
      GraspController c(hand, plan, strategy, ControllerParams{});
      testing::ModelSim sim(hand, 5);
      sim.coriolis = false;
      sim.substeps = 2;
      sim.state.q = plan.open_posture();
      // held in place, so that every finger of every form touches it (the non-adaptive fingers
      // reach a displaced object only when it is where it was expected)
      sim.place_object(plan, strategy == Strategy::kAdaptive ? Eigen::Vector2d(-0.02, 0.005)
                                                             : Eigen::Vector2d::Zero());
      sim.movable = false;
      TorqueCommand cmd;
      long in_steps = 0;
      bool grasped = false;
      for (int i = 0; i < 2500; ++i) {
        if (i == 50) c.start_closing(sim.state.time);
        if (i == 2300) c.release(sim.state.time);
        sim.advance(cmd);
        sim.measure();
        const long before = test::allocations();
        c.set_gravity(Eigen::Vector3d(0.0, 0.0, kStandardGravity));
        c.step(sim.state, cmd);
        in_steps += test::allocations() - before;
        grasped = grasped || c.phase() == GraspPhase::kGrasped;
      }
      EXPECT_EQ(in_steps, 0) << "form " << form << " " << to_string(strategy);
      // every phase was visited
      EXPECT_TRUE(grasped) << "form " << form << " " << to_string(strategy);
      EXPECT_EQ(c.phase(), GraspPhase::kReleased);
    }
  }
}

}  // namespace
}  // namespace graspctl
