#pragma once
//! The 3D snapshot of a trial at one moment (Fig. 6-style pictures): the hand's links and
//! fingertips, the object and the table, shaded with fixed-function OpenGL lighting, seen from a
//! fixed three-quarter view.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "render/canvas.hpp"
#include "render/image.hpp"

namespace graspctl::render {

//! The primitive shapes a scene is made of.
enum class Primitive { kBox, kSphere, kCylinder, kCapsule };

//! One shape of a scene: a primitive of some body at one moment.
struct SceneShape {
  std::string body;  //!< "table", "palm", "object", "index.distal", ...
  Primitive shape = Primitive::kBox;
  //! Box: edge lengths; sphere: (r, r, r); cylinder and capsule: (r, r, straight length along
  //! the shape's z axis) [m] (3)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d world_T_shape = Eigen::Isometry3d::Identity();  //!< pose in the world [m]
  Color colour{0.7f, 0.7f, 0.7f, 1.0f};
};

//! Every shape of the world at one moment; z is up.
struct Scene {
  double time = 0.0;    //!< [s]
  std::string caption;  //!< drawn at the top left, e.g. "adaptive, offset (20, 0) mm, t = 1.20 s"
  std::vector<SceneShape> shapes;
};

//! Accepts "box", "sphere", "cylinder" and "capsule"; throws RenderError otherwise.
Primitive parse_primitive(std::string_view name);

//! Converts a snapshot of the simulated world (anything with a time and shapes that have body,
//! shape, size, world_T_shape and an RGBA colour array, the shape naming itself through
//! to_string) into a Scene, without this library depending on the simulation.
template <class Snapshot>
Scene scene_from_snapshot(const Snapshot& snapshot, std::string caption = {}) {
  Scene scene;
  scene.time = snapshot.time;
  scene.caption = std::move(caption);
  for (const auto& s : snapshot.shapes) {
    scene.shapes.push_back({s.body,
                            parse_primitive(to_string(s.shape)),
                            s.size,
                            s.world_T_shape,
                            {s.colour[0], s.colour[1], s.colour[2], s.colour[3]}});
  }
  return scene;
}

//! A camera looking at target from azimuth and elevation at distance, with a vertical field of
//! view; z is up.
struct View {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  //!< the point looked at [m] (3)
  double distance = 0.5;                             //!< from the target [m]
  double azimuth = -0.9;    //!< camera direction about z from the world's +x axis [rad]
  double elevation = 0.55;  //!< camera height angle above the horizontal [rad]
  double fov_y = 0.6;       //!< vertical field of view [rad]

  //! The fixed three-quarter view, from the front right and above, framing every shape except
  //! the table.
  static View three_quarter(const Scene& scene);
};

//! Where a world point lands in a picture of width x height rendered from view [pixels],
//! origin at the top left.
Eigen::Vector2d project(const View& view, int width, int height, const Eigen::Vector3d& world_p);

//! Renders the scene as an image of width x height pixels. Throws RenderError for an empty scene
//! or a shape with a size that is not positive and finite (naming the body).
Image render_snapshot(const Scene& scene, const View& view, int width = 1024, int height = 768);
//! Renders the scene and writes it as PNG (temporary file, then rename); the same as
//! write_snapshot.
void render_snapshot(const Scene& scene, const View& view, const std::filesystem::path& path,
                     int width = 1024, int height = 768);
//! Renders the scene and writes it as PNG (temporary file, then rename).
void write_snapshot(const Scene& scene, const View& view, const std::filesystem::path& path,
                    int width = 1024, int height = 768);

}  // namespace graspctl::render
