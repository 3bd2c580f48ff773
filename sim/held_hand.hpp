#pragma once
//! A simulated hand held still for a real-hand path: the palm stays at the planned pre-grasp pose
//! above the object's expected place, every finger starts open, and the object stands on the
//! table at an offset from that place. There is no arm and no script: whoever drives the hand's
//! backend (the hand emulator serving it on a bus, in practice) decides what the fingers do, as
//! an operator's real hand on a fixed arm. Used by `graspctl hand-emulator` and by the `emulator`
//! campaign backend.

#include <cstdint>
#include <memory>

#include "controller/contact_detector.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/grasp_types.hpp"
#include "controller/hand_model.hpp"
#include "protocol/object_catalogue.hpp"
#include "sim/scene.hpp"
#include "sim/sim_backend.hpp"

namespace graspctl::sim {

//! What the held hand holds and where.
struct HeldHandSetup {
  const HandModel* hand = nullptr;      //!< null: default_hand_model(); must outlive it
  const ObjectModel* object = nullptr;  //!< required; must outlive it
  int form = 2;                         //!< finger form whose pre-grasp pose the palm holds
  Approach approach = Approach::kTop;
  double offset_x = 0.0;        //!< the object's offset from its expected place
  double offset_y = 0.0;        //!<   along the table's x and y axes [m]
  double cycle_period = 0.001;  //!< the hand's control period [s], a whole number of physics steps
  double torque_noise = kTorqueSensorNoise;  //!< torque sensor noise [Nm]
  std::uint64_t seed = 1;                    //!< seeds the sensor noise
  PhysicsParams physics;                     //!< the world's parameters
  Engine engine = Engine::kOde;              //!< the engine the world runs on
};

//! The scene and its simulated hand. Set-up throws ConfigError (no object, a form the hand does
//! not have, a cycle that is not a whole number of physics steps); the backend never throws.
class HeldHand {
 public:
  explicit HeldHand(const HeldHandSetup& setup);
  HeldHand(const HeldHand&) = delete;
  HeldHand& operator=(const HeldHand&) = delete;

  Scene& scene() noexcept { return *scene_; }
  const Scene& scene() const noexcept { return *scene_; }
  //! The simulated hand: read, write, wait_next_cycle step the world by one cycle.
  SimBackend& backend() noexcept { return *backend_; }
  //! The plan whose pre-grasp pose the palm holds (planned for the object at its expected place).
  const GraspPlan& plan() const noexcept { return plan_; }

 private:
  GraspPlan plan_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<SimBackend> backend_;
};

}  // namespace graspctl::sim
