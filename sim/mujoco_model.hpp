#pragma once
//! The MJCF of one scene, generated from the hand model, the object and the physics parameters
//! (docs/simulation.md, "MuJoCo"): the palm welded to its mocap target, the fingers' bodies and
//! joints, the tendon's joint equality, the object's parts with their mass spread by volume, and
//! the explicit list of contact pairs that mirrors the ODE scene's filter, each with its own
//! friction and softness. The names it gives are how MujocoScene finds its bodies again.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace graspctl::sim::mjcf {

//! Room in MuJoCo's fixed-size buffers (2.2.2 sizes them once): contacts beyond it are dropped
//! with a warning, counted as a solver message; a 5-finger grasp makes about 10 (each fingertip
//! sphere and the end of its distal capsule give one each).
inline constexpr int kMaxContacts = 64;

//! The model's text for the set-up, with the mounted fingers given by model index.
std::string write_model(const SceneSetup& setup, const PhysicsParams& physics,
                        const std::vector<int>& fingers);

//! The time constant of the palm's weld to its target: the shortest MuJoCo steps (its refsafe
//! floor), so that with damping ratio 1 the palm follows its target within a step [s].
double weld_time_constant(const PhysicsParams& physics);

//! The object's mass spread over its parts by volume: its centre of mass and inertia about it,
//! both in the object's base frame.
struct MassProperties {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      //!< [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  //!< [kg m^2]
};
MassProperties object_mass(const ObjectModel& o);

//! The names of the model's elements: link l of finger f (its body and its capsule), the
//! fingertip sphere, joint j (abduction, base flexion, medial, distal), object part i's geom.
std::string geom_name(int f, int l);
std::string tip_name(int f);
std::string joint_name(int f, int j);
std::string object_geom_name(std::size_t i);

}  // namespace graspctl::sim::mjcf
