#pragma once
//! The scene on MuJoCo 2.2.2. The model is MJCF generated in memory from the hand model, the
//! object and the physics parameters (never a model file), loaded through MuJoCo's virtual file
//! system. The palm is a free body welded to a mocap body that the scripted arm pose moves; the
//! fingers hang from the palm, each link a body with its capsule (the distal one with the
//! fingertip sphere), abduction and base flexion two hinges of the proximal body, the tendon a
//! joint equality (distal = coupling * medial). Which geoms collide is an explicit list of contact
//! pairs that mirrors the ODE scene's filter, each pair with its own friction and softness.
//! docs/simulation.md ("MuJoCo") maps every element and says where it differs from ODE.
//!
//! MuJoCo's data is private to each scene and MuJoCo has no global state in a step, so scenes
//! step in parallel threads and replay exactly. No global MuJoCo handler is installed: warnings
//! are read from the scene's own mjData, and the model is sized so that a step cannot run out of
//! memory (MuJoCo's errors would end the process).

#include <memory>
#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace graspctl::sim {

//! The MuJoCo model and data of one trial.
class MujocoScene final : public Scene {
 public:
  //! Builds the model; throws ConfigError if the set-up is incomplete, out of the joint limits,
  //! or MuJoCo refuses the generated model (the message is MuJoCo's).
  explicit MujocoScene(const SceneSetup& setup, const PhysicsParams& physics = {});
  ~MujocoScene() override;
  MujocoScene(const MujocoScene&) = delete;
  MujocoScene& operator=(const MujocoScene&) = delete;

  Engine engine() const noexcept override { return Engine::kMujoco; }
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

  //! The MJCF text the model was loaded from.
  const std::string& mjcf() const noexcept;
  //! Constraint rows of MuJoCo's last step (equalities, joint limits, contacts) [-].
  int constraint_rows() const noexcept;

  struct Impl;

 private:
  void build(const SceneSetup& setup);
  void drive_palm() noexcept;
  void apply_forces(const FingerMatrix& tau) noexcept;
  void measure_contacts() noexcept;
  bool read_warnings() noexcept;
  bool check_sane() const noexcept;

  std::unique_ptr<Impl> impl_;
};

}  // namespace graspctl::sim
