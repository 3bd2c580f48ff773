#include "sim/held_hand.hpp"

#include "controller/errors.hpp"
#include "protocol/data_files.hpp"

namespace graspctl::sim {
namespace {

GraspPlan plan_for(const HeldHandSetup& s) {
  if (s.object == nullptr) throw ConfigError("held hand: no object given");
  const HandModel& hand = s.hand != nullptr ? *s.hand : default_hand_model();
  return plan_grasp(hand, s.form, s.approach, expected_object(*s.object));
}

}  // namespace

HeldHand::HeldHand(const HeldHandSetup& s) : plan_(plan_for(s)) {
  const HandModel& hand = s.hand != nullptr ? *s.hand : default_hand_model();
  physics_steps_per_cycle(s.cycle_period, s.physics.step);
  // the expected object's frame is the world frame: the palm holds the pre-grasp pose above it
  SceneSetup setup;
  setup.hand = &hand;
  setup.world_T_palm = plan_.object_T_palm;
  setup.q_initial = plan_.open_posture();
  setup.object = s.object;
  setup.world_T_object =
      Eigen::Translation3d(s.offset_x, s.offset_y, 0) * Eigen::Isometry3d::Identity();
  scene_ = make_scene(setup, s.physics, s.engine);
  backend_ =
      std::make_unique<SimBackend>(*scene_, s.cycle_period, SensorParams{s.torque_noise, s.seed});
}

}  // namespace graspctl::sim
