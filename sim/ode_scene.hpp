#pragma once
//! The scene on ODE, stepped with dWorldStep (the exact solver: trials replay to the last digit
//! in any thread). Abduction and base flexion form a universal joint (two hinges about
//! perpendicular axes through one point), medial and distal flexion are hinges; the tendon is the
//! gear pair it is equivalent to (ODE's transmission joint, one equality row); the palm and each
//! finger's mount are kinematic bodies that follow the scripted arm pose exactly.

#include <memory>

#include "sim/scene.hpp"

namespace graspctl::sim {

//! The ODE world of one trial.
class OdeScene final : public Scene {
 public:
  //! Builds the world; throws ConfigError if the setup is incomplete or out of the joint limits.
  explicit OdeScene(const SceneSetup& setup, const PhysicsParams& physics = {});
  ~OdeScene() override;
  OdeScene(const OdeScene&) = delete;
  OdeScene& operator=(const OdeScene&) = delete;

  Engine engine() const noexcept override { return Engine::kOde; }
  void move_palm_to(const Eigen::Isometry3d& world_T_palm, int steps) noexcept override;
  PhysicsStatus step(const FingerMatrix& tau) noexcept override;
  void joint_state(FingerMatrix& q, FingerMatrix& dq) const noexcept override;
  double coupling_error(int f) const noexcept override;
  Eigen::Isometry3d palm_pose() const noexcept override;
  Eigen::Isometry3d link_pose(int f, int l) const noexcept override;
  Eigen::Isometry3d object_pose() const noexcept override;
  Eigen::Vector3d object_com() const noexcept override;
  Eigen::Vector3d object_velocity() const noexcept override;
  Eigen::Vector3d object_angular_velocity() const noexcept override;
  std::vector<ObjectContact> object_contacts() const override;
  double height_above_object() const noexcept override;
  SceneSnapshot snapshot() const override;
  bool ready_this_thread() noexcept override;

  struct Impl;

 private:
  void build_hand();
  void build_palm(const Eigen::Isometry3d& world_T_palm);
  void build_finger(int f, const Eigen::Isometry3d& world_T_palm);
  void build_link(int f, int l, const Eigen::Isometry3d& frame);
  void build_finger_joints(int f, const std::array<Eigen::Isometry3d, 4>& frames);
  void build_object(const SceneSetup& setup);
  void place_fingers(const FingerMatrix& q);
  void drive_palm() noexcept;
  void collide() noexcept;
  void measure_contacts() noexcept;
  void couple_distal_joint(int f);
  bool check_sane() const noexcept;

  std::unique_ptr<Impl> impl_;
};

}  // namespace graspctl::sim
