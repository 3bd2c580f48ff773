#include "controller/approach_clearance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "controller/kinematics.hpp"

namespace graspctl {
namespace {

// samples along a capsule's axis: 2.5 mm apart on the shipped 55 mm proximal link
constexpr int kSamples = 22;
// the palm's inner face, sampled on a grid of kFaceGrid x kFaceGrid points
constexpr int kFaceGrid = 7;

// distance of the point p (object frame) from the widened object, swept backwards along the
// approach: from the top the hand came down, so p passed every height above it; from the side
// it came along +y, so p passed every y below it
double swept_distance(const Eigen::Vector3d& p, const WidenedObject& o, Approach approach) {
  const double dx = std::max(std::abs(p.x()) - o.error.x(), 0.0);
  const double dy = approach == Approach::kTop ? std::max(std::abs(p.y()) - o.error.y(), 0.0)
                                               : std::max(-o.error.y() - p.y(), 0.0);
  const double across = std::hypot(dx, dy);
  if (o.ball) {
    const double centre = 0.5 * o.height;
    const double dz =
        approach == Approach::kTop ? std::max(p.z() - centre, 0.0) : std::abs(p.z() - centre);
    return std::max(std::hypot(across, dz) - o.radius, 0.0);
  }
  const double dz = std::max({p.z() - o.height, -p.z(), 0.0});
  return std::hypot(std::max(across - o.radius, 0.0), dz);
}

}  // namespace

std::vector<HandPart> hand_parts(const HandModel& model, const FingerMatrix& q) {
  std::vector<HandPart> parts;
  for (int f = 0; f < model.finger_count(); ++f) {
    const FingerModel& fin = model.fingers()[static_cast<std::size_t>(f)];
    const FingerFrames frames = finger_frames(fin, q.col(f));
    for (int l = 0; l < kLinksPerFinger - 1; ++l) {
      const auto ls = static_cast<std::size_t>(l);
      const Eigen::Isometry3d& t = frames.link[ls];
      parts.push_back({t.translation(), t * Eigen::Vector3d(0, 0, fin.links[ls].length),
                       fin.links[ls].radius, f, l});
    }
  }
  const Eigen::Vector3d half = 0.5 * model.palm().size;
  for (int i = 0; i < kFaceGrid; ++i) {
    for (int j = 0; j < kFaceGrid; ++j) {
      const Eigen::Vector3d p((2.0 * i / (kFaceGrid - 1) - 1.0) * half.x(),
                              (2.0 * j / (kFaceGrid - 1) - 1.0) * half.y(), 0.0);
      parts.push_back({p, p, 0.0, -1, -1});
    }
  }
  return parts;
}

double swept_clearance(const HandPart& part, const WidenedObject& object, Approach approach) {
  double least = std::numeric_limits<double>::infinity();
  const int samples = part.a == part.b ? 1 : kSamples;
  for (int i = 0; i < samples; ++i) {
    const double s = samples == 1 ? 0.0 : static_cast<double>(i) / (samples - 1);
    least = std::min(least, swept_distance(part.a + s * (part.b - part.a), object, approach));
  }
  return least - part.radius;
}

Clearance least_clearance(const std::vector<HandPart>& parts, const WidenedObject& object,
                          Approach approach) {
  Clearance c{std::numeric_limits<double>::infinity(), -1, -1};
  for (const HandPart& p : parts) {
    const double d = swept_clearance(p, object, approach);
    if (d < c.clearance) c = {d, p.finger, p.link};
  }
  return c;
}

std::string part_name(const HandModel& model, int finger, int link) {
  if (finger < 0) return "the palm";
  static constexpr std::array<const char*, 2> kLinks = {"proximal", "medial"};
  return fmt::format("the {}'s {} link", model.fingers()[static_cast<std::size_t>(finger)].name,
                     kLinks[static_cast<std::size_t>(std::clamp(link, 0, 1))]);
}

}  // namespace graspctl
