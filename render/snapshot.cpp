#include "render/snapshot.hpp"

#include <GL/gl.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "render/plot.hpp"
#include "render/render_target.hpp"

namespace graspctl::render {
namespace {

constexpr int kSlices = 48;  // facets around a round shape
constexpr int kStacks = 24;  // facets from pole to pole of a sphere

struct Camera {
  Eigen::Matrix4d projection;
  Eigen::Matrix4d view;
};

Eigen::Vector3d camera_position(const View& v) {
  const double c = std::cos(v.elevation);
  return v.target + v.distance * Eigen::Vector3d(c * std::cos(v.azimuth), c * std::sin(v.azimuth),
                                                 std::sin(v.elevation));
}

// the usual look-at and perspective matrices (OpenGL conventions, column vectors)
Camera make_camera(const View& v, int width, int height) {
  const Eigen::Vector3d eye = camera_position(v);
  const Eigen::Vector3d f = (v.target - eye).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Camera cam;
  cam.view.setIdentity();
  cam.view.block<1, 3>(0, 0) = s.transpose();
  cam.view.block<1, 3>(1, 0) = u.transpose();
  cam.view.block<1, 3>(2, 0) = -f.transpose();
  cam.view(0, 3) = -s.dot(eye);
  cam.view(1, 3) = -u.dot(eye);
  cam.view(2, 3) = f.dot(eye);
  const double aspect = static_cast<double>(width) / height;
  const double near = v.distance * 0.05;
  const double far = v.distance * 30.0;
  const double t = 1.0 / std::tan(v.fov_y / 2);
  cam.projection.setZero();
  cam.projection(0, 0) = t / aspect;
  cam.projection(1, 1) = t;
  cam.projection(2, 2) = (far + near) / (near - far);
  cam.projection(2, 3) = 2 * far * near / (near - far);
  cam.projection(3, 2) = -1;
  return cam;
}

void normal_vertex(const Eigen::Vector3d& n, const Eigen::Vector3d& p) {
  glNormal3d(n.x(), n.y(), n.z());
  glVertex3d(p.x(), p.y(), p.z());
}

void draw_box(const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = size / 2;
  glBegin(GL_QUADS);
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const int a = (axis + 1) % 3;
      const int b = (axis + 2) % 3;
      // corners counter-clockwise seen from outside
      const double ca[] = {-1, 1, 1, -1};
      const double cb[] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        const int kk = sign > 0 ? k : 3 - k;
        Eigen::Vector3d p;
        p[axis] = sign * h[axis];
        p[a] = ca[kk] * h[a];
        p[b] = cb[kk] * h[b];
        normal_vertex(n, p);
      }
    }
  }
  glEnd();
}

// a sphere cap band from polar angle t0 to t1, centred at z = dz
void draw_sphere_part(double r, double t0, double t1, int stacks, double dz) {
  for (int i = 0; i < stacks; ++i) {
    const double a0 = t0 + (t1 - t0) * i / stacks;
    const double a1 = t0 + (t1 - t0) * (i + 1) / stacks;
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= kSlices; ++j) {
      const double phi = 2 * std::numbers::pi * j / kSlices;
      for (double a : {a1, a0}) {
        const Eigen::Vector3d n(std::sin(a) * std::cos(phi), std::sin(a) * std::sin(phi),
                                std::cos(a));
        normal_vertex(n, r * n + Eigen::Vector3d(0, 0, dz));
      }
    }
    glEnd();
  }
}

void draw_tube(double r, double len) {
  glBegin(GL_QUAD_STRIP);
  for (int j = 0; j <= kSlices; ++j) {
    const double phi = 2 * std::numbers::pi * j / kSlices;
    const Eigen::Vector3d n(std::cos(phi), std::sin(phi), 0);
    normal_vertex(n, r * n + Eigen::Vector3d(0, 0, len / 2));
    normal_vertex(n, r * n - Eigen::Vector3d(0, 0, len / 2));
  }
  glEnd();
}

void draw_disc(double r, double z, double sign) {
  glBegin(GL_TRIANGLE_FAN);
  normal_vertex({0, 0, sign}, {0, 0, z});
  for (int j = 0; j <= kSlices; ++j) {
    const double phi = 2 * std::numbers::pi * j / kSlices * sign;
    normal_vertex({0, 0, sign}, {r * std::cos(phi), r * std::sin(phi), z});
  }
  glEnd();
}

void draw_shape(const SceneShape& s) {
  const double r = s.size.x();
  const double len = s.size.z();
  switch (s.shape) {
    case Primitive::kBox:
      draw_box(s.size);
      break;
    case Primitive::kSphere:
      draw_sphere_part(r, 0, std::numbers::pi, kStacks, 0);
      break;
    case Primitive::kCylinder:
      draw_tube(r, len);
      draw_disc(r, len / 2, 1);
      draw_disc(r, -len / 2, -1);
      break;
    case Primitive::kCapsule:
      draw_tube(r, len);
      draw_sphere_part(r, 0, std::numbers::pi / 2, kStacks / 2, len / 2);
      draw_sphere_part(r, std::numbers::pi / 2, std::numbers::pi, kStacks / 2, -len / 2);
      break;
  }
}

void validate(const Scene& scene) {
  if (scene.shapes.empty()) throw RenderError("snapshot: the scene has no shapes");
  for (const SceneShape& s : scene.shapes) {
    const bool round = s.shape != Primitive::kBox;
    const bool ok = s.size.allFinite() && s.size.x() > 0 && (round || (s.size.array() > 0).all()) &&
                    (s.shape != Primitive::kCylinder || s.size.z() > 0) && s.size.z() >= 0 &&
                    s.world_T_shape.matrix().allFinite();
    if (!ok) {
      throw RenderError(fmt::format(
          "snapshot: shape of body '{}' has size ({}, {}, {}) m or a pose that is not finite: "
          "expected positive, finite sizes",
          s.body, s.size.x(), s.size.y(), s.size.z()));
    }
  }
}

// radius of a sphere around the shape's origin that holds it [m]
double bounding_radius(const SceneShape& s) {
  switch (s.shape) {
    case Primitive::kBox:
      return s.size.norm() / 2;
    case Primitive::kSphere:
      return s.size.x();
    case Primitive::kCylinder:
      return std::hypot(s.size.x(), s.size.z() / 2);
    case Primitive::kCapsule:
      return s.size.x() + s.size.z() / 2;
  }
  return 0.0;
}

}  // namespace

Primitive parse_primitive(std::string_view name) {
  if (name == "box") return Primitive::kBox;
  if (name == "sphere") return Primitive::kSphere;
  if (name == "cylinder") return Primitive::kCylinder;
  if (name == "capsule") return Primitive::kCapsule;
  throw RenderError(
      fmt::format("shape '{}': expected one of box, sphere, cylinder, capsule", name));
}

View View::three_quarter(const Scene& scene) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const SceneShape& s : scene.shapes) {
    if (s.body == "table") continue;
    const Eigen::Vector3d c = s.world_T_shape.translation();
    const double r = bounding_radius(s);
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(r));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(r));
  }
  View v;
  if (!lo.allFinite()) return v;
  v.target = (lo + hi) / 2;
  // far enough that the bounding sphere fits the vertical field of view, with a margin
  const double radius = std::max((hi - lo).norm() / 2, 0.02);
  v.distance = radius / std::sin(v.fov_y / 2) * 1.1;
  return v;
}

Eigen::Vector2d project(const View& view, int width, int height, const Eigen::Vector3d& world_p) {
  const Camera cam = make_camera(view, width, height);
  const Eigen::Vector4d clip = cam.projection * cam.view * world_p.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return {(ndc.x() + 1) / 2 * width, (1 - ndc.y()) / 2 * height};
}

Image render_snapshot(const Scene& scene, const View& view, int width, int height) {
  validate(scene);
  if (!(view.distance > 0) || !(view.fov_y > 0) || !(view.fov_y < std::numbers::pi) ||
      !view.target.allFinite()) {
    throw RenderError(
        "snapshot: the view needs a finite target, a positive distance and a field "
        "of view between 0 and pi");
  }
  const Font regular(Font::default_file());
  const Font bold(Font::default_file(true));
  auto target = make_render_target(width, height);
  const Camera cam = make_camera(view, width, height);

  glViewport(0, 0, width, height);
  glClearColor(0.92f, 0.94f, 0.97f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  // no culling: every primitive is closed and the depth test hides its far side
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(cam.projection.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(cam.view.data());

  // a key light from above the camera's right shoulder and a weaker fill from the other side,
  // both fixed in the world (set while the modelview holds the camera)
  glEnable(GL_LIGHTING);
  glEnable(GL_NORMALIZE);
  const Eigen::Vector3d eye_dir = (camera_position(view) - view.target).normalized();
  const Eigen::Vector3d key = (eye_dir + Eigen::Vector3d(0.3, -0.4, 1.2)).normalized();
  const Eigen::Vector3d fill = (Eigen::Vector3d(-eye_dir.x(), -eye_dir.y(), 0.6)).normalized();
  const GLfloat key_pos[] = {float(key.x()), float(key.y()), float(key.z()), 0.0f};
  const GLfloat fill_pos[] = {float(fill.x()), float(fill.y()), float(fill.z()), 0.0f};
  const GLfloat key_diffuse[] = {0.75f, 0.75f, 0.75f, 1.0f};
  const GLfloat fill_diffuse[] = {0.25f, 0.25f, 0.27f, 1.0f};
  const GLfloat specular[] = {0.25f, 0.25f, 0.25f, 1.0f};
  const GLfloat ambient[] = {0.28f, 0.28f, 0.30f, 1.0f};
  const GLfloat none[] = {0, 0, 0, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glEnable(GL_LIGHT1);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  glLightfv(GL_LIGHT1, GL_SPECULAR, none);
  glLightfv(GL_LIGHT1, GL_AMBIENT, none);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const GLfloat mat_specular[] = {0.3f, 0.3f, 0.3f, 1.0f};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, mat_specular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24.0f);

  for (const SceneShape& s : scene.shapes) {
    glPushMatrix();
    glMultMatrixd(s.world_T_shape.matrix().data());
    glColor4f(s.colour.r, s.colour.g, s.colour.b, 1.0f);
    draw_shape(s);
    glPopMatrix();
  }
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);

  // the caption over the picture
  if (!scene.caption.empty()) {
    Canvas canvas(*target, regular, bold);
    const int px = std::clamp(static_cast<int>(std::lround(height / 40.0)), 9, 40);
    canvas.text({px * 0.8, px * 0.6}, scene.caption, px, palette::kText, HAlign::kLeft,
                VAlign::kTop, true);
  }
  return target->capture();
}

void render_snapshot(const Scene& scene, const View& view, const std::filesystem::path& path,
                     int width, int height) {
  write_png(render_snapshot(scene, view, width, height), path);
}

void write_snapshot(const Scene& scene, const View& view, const std::filesystem::path& path,
                    int width, int height) {
  write_png(render_snapshot(scene, view, width, height), path);
}

}  // namespace graspctl::render
