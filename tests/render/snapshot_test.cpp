// The 3D snapshot: the object's colour shows where the object is, the table's where the table
// is, the same scene gives the same bytes, a simulation-like snapshot converts, bad scenes are
// refused.
#include "render/snapshot.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace graspctl::render {
namespace {

constexpr Color kObject{0.95f, 0.55f, 0.10f, 1};
constexpr Color kTable{0.55f, 0.45f, 0.35f, 1};
constexpr Color kHand{0.75f, 0.77f, 0.80f, 1};

SceneShape shape(std::string body, Primitive p, const Eigen::Vector3d& size,
                 const Eigen::Vector3d& at, Color c) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = at;
  return {std::move(body), p, size, pose, c};
}

// a glue stick on the table, a palm above it, two fingers beside it along x
Scene grasp_scene() {
  Scene s;
  s.time = 1.25;
  s.caption = "adaptive, t = 1.25 s";
  s.shapes.push_back(shape("table", Primitive::kBox, {0.8, 0.8, 0.04}, {0, 0, -0.02}, kTable));
  s.shapes.push_back(
      shape("object", Primitive::kCylinder, {0.015, 0.015, 0.10}, {0, 0, 0.05}, kObject));
  s.shapes.push_back(shape("palm", Primitive::kBox, {0.09, 0.11, 0.03}, {0, 0, 0.20}, kHand));
  for (double x : {-0.035, 0.035}) {
    s.shapes.push_back(
        shape("finger", Primitive::kCapsule, {0.009, 0.009, 0.10}, {x, 0, 0.12}, kHand));
    s.shapes.push_back(
        shape("tip", Primitive::kSphere, {0.009, 0.009, 0.009}, {x, 0, 0.06}, kHand));
  }
  return s;
}

// the direction of a pixel's colour against a colour's: 1 when they have the same hue and
// saturation, whatever the shading
double colour_cosine(Rgba8 p, Color c) {
  const Eigen::Vector3d a(p.r, p.g, p.b);
  const Eigen::Vector3d b(c.r, c.g, c.b);
  return a.normalized().dot(b.normalized());
}

TEST(Snapshot, ObjectColourShowsWhereTheObjectIs) {
  const Scene scene = grasp_scene();
  const View view = View::three_quarter(scene);
  const Image image = render_snapshot(scene, view, 800, 600);
  // the object's middle, and points up and down its axis
  for (double z : {0.02, 0.05, 0.085}) {
    const Eigen::Vector2d p = project(view, 800, 600, {0, 0, z});
    ASSERT_GT(p.x(), 0);
    ASSERT_LT(p.x(), 800);
    const Rgba8 px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
    EXPECT_GT(colour_cosine(px, kObject), 0.99)
        << "z " << z << ": " << int(px.r) << "," << int(px.g) << "," << int(px.b);
    EXPECT_GT(px.r, 100);  // lit, not black
  }
  // the table beside the object, and the hand's grey on a fingertip
  const Eigen::Vector2d t = project(view, 800, 600, {0.07, 0.05, 0.0});
  const Rgba8 table = image.pixel(static_cast<int>(t.x()), static_cast<int>(t.y()));
  EXPECT_GT(colour_cosine(table, kTable), 0.99);
  EXPECT_LT(colour_cosine(table, kObject), 0.985);
  const Eigen::Vector2d h = project(view, 800, 600, {0, 0, 0.21});
  const Rgba8 hand = image.pixel(static_cast<int>(h.x()), static_cast<int>(h.y()));
  EXPECT_GT(colour_cosine(hand, kHand), 0.99);
}

TEST(Snapshot, AnObjectMovedAwayIsNotThereAnyMore) {
  Scene scene = grasp_scene();
  const View view = View::three_quarter(scene);
  scene.shapes[1].world_T_shape.translation() =
      Eigen::Vector3d(0.0, 0.25, 0.05);  // slid off to the side
  const Image image = render_snapshot(scene, view, 800, 600);
  const Eigen::Vector2d p = project(view, 800, 600, {0, 0, 0.02});
  const Rgba8 px = image.pixel(static_cast<int>(p.x()), static_cast<int>(p.y()));
  EXPECT_LT(colour_cosine(px, kObject), 0.99);
}

TEST(Snapshot, SameSceneSameBytes) {
  const Scene scene = grasp_scene();
  const View view = View::three_quarter(scene);
  const auto a = encode_png(render_snapshot(scene, view, 400, 300));
  EXPECT_EQ(a, encode_png(render_snapshot(scene, view, 400, 300)));
  Scene moved = scene;
  moved.shapes[1].world_T_shape.translation().x() += 0.005;
  EXPECT_NE(a, encode_png(render_snapshot(moved, view, 400, 300)));
}

// the shape of the simulation's snapshot, as the template adapter sees it
namespace fake_sim {
enum class Shape { kCylinder, kBox };
const char* to_string(Shape s) {
  return s == Shape::kBox ? "box" : "cylinder";
}
struct ShapeSnapshot {
  std::string body;
  Shape shape;
  Eigen::Vector3d size;
  Eigen::Isometry3d world_T_shape;
  std::array<float, 4> colour;
};
struct SceneSnapshot {
  double time;
  std::vector<ShapeSnapshot> shapes;
};
}  // namespace fake_sim

TEST(Snapshot, ConvertsASimulationSnapshot) {
  fake_sim::SceneSnapshot snap{2.0,
                               {{"object",
                                 fake_sim::Shape::kCylinder,
                                 {0.02, 0.02, 0.1},
                                 Eigen::Isometry3d::Identity(),
                                 {1, 0, 0, 1}},
                                {"table",
                                 fake_sim::Shape::kBox,
                                 {1, 1, 0.04},
                                 Eigen::Isometry3d::Identity(),
                                 {0.5, 0.5, 0.5, 1}}}};
  const Scene scene = scene_from_snapshot(snap, "caption");
  ASSERT_EQ(scene.shapes.size(), 2u);
  EXPECT_EQ(scene.shapes[0].shape, Primitive::kCylinder);
  EXPECT_EQ(scene.shapes[1].shape, Primitive::kBox);
  EXPECT_FLOAT_EQ(scene.shapes[0].colour.r, 1.0f);
  EXPECT_EQ(scene.caption, "caption");
  EXPECT_DOUBLE_EQ(scene.time, 2.0);
  EXPECT_THROW(parse_primitive("cone"), RenderError);
}

TEST(Snapshot, BadScenesAreRefusedNamingTheBody) {
  EXPECT_THROW(render_snapshot(Scene{}, View{}, 200, 200), RenderError);
  Scene scene = grasp_scene();
  scene.shapes[2].size.x() = -1;
  try {
    render_snapshot(scene, View::three_quarter(scene), 200, 200);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("palm"), std::string::npos) << e.what();
  }
  scene = grasp_scene();
  View view = View::three_quarter(scene);
  view.distance = 0;
  EXPECT_THROW(render_snapshot(scene, view, 200, 200), RenderError);
}

}  // namespace
}  // namespace graspctl::render
