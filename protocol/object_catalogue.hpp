#pragma once
//! The catalogue of graspable objects: each one a rigid body made of ODE primitives (cylinders,
//! boxes, spheres, capsules), with its mass, friction and colour. The catalogue is a data file
//! (data/objects.toml) that users extend; loading it checks every field and names the file, line
//! and field of any error.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "controller/grasp_plan.hpp"

namespace graspctl {

//! The primitive shapes an object is built from.
enum class Shape : int { kCylinder = 0, kBox = 1, kSphere = 2, kCapsule = 3 };

//! "cylinder", "box", "sphere" or "capsule".
const char* to_string(Shape shape) noexcept;

//! One primitive part of an object, placed in the object's base frame (origin at the centre of
//! its footprint on the table, z up). Cylinders and capsules run along their own z axis.
struct ObjectPart {
  Shape shape = Shape::kCylinder;
  //! Box: edge lengths; cylinder and capsule: (radius, radius, length of the straight part);
  //! sphere: (radius, radius, radius) [m] (3)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d base_T_part = Eigen::Isometry3d::Identity();  //!< placement of the part
};

//! One catalogue entry.
struct ObjectModel {
  std::string id;           //!< what users name it by: "glue_stick"
  std::string description;  //!< a few words for tables and pictures
  double mass = 0.0;        //!< [kg], spread over the parts by volume
  double friction = 0.5;    //!< Coulomb friction coefficient of its surface [-]
  std::array<float, 4> colour{0.7F, 0.7F, 0.7F, 1.0F};  //!< RGBA in 0..1
  std::vector<ObjectPart> parts;                        //!< at least one
  //! Height above the table at which fingertips grasp it from the side or the top [m].
  double grasp_height = 0.0;
  //! grasp_height is the entry's own (grasp_height_mm), not the default
  bool own_grasp_height = false;
  //! Width of the object along the hand's closing direction at the grasp height [m].
  double grasp_width = 0.0;
  //! Height of the object's top above the table [m].
  double height = 0.0;
};

//! The object catalogue.
//! What the grasp planner is told of an object: the expected object of its catalogue entry.
ExpectedObject expected_object(const ObjectModel& object) noexcept;

class ObjectCatalogue {
 public:
  explicit ObjectCatalogue(std::vector<ObjectModel> objects);

  //! Loads and checks a catalogue file; throws ConfigError naming the file, line and field.
  static ObjectCatalogue from_file(const std::filesystem::path& path);
  //! Parses catalogue text; source names it in error messages.
  static ObjectCatalogue from_toml(std::string_view text, std::string_view source);
  //! The catalogue shipped in data/objects.toml (loaded once, then shared read-only).
  static const ObjectCatalogue& default_catalogue();

  const std::vector<ObjectModel>& objects() const noexcept { return objects_; }
  bool contains(std::string_view id) const noexcept;
  //! The object with that id; throws ConfigError listing the ids that exist.
  const ObjectModel& get(std::string_view id) const;

 private:
  std::vector<ObjectModel> objects_;
};

}  // namespace graspctl
