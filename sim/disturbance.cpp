#include "sim/disturbance.hpp"

#include <algorithm>

namespace graspctl::sim {
namespace {

// a recovered object is nearly at rest in the still hand [m/s]
constexpr double kRestSpeed = 0.02;

}  // namespace

PullTest::PullTest(const Eigen::Vector3d& direction, double peak, double ramp, double threshold,
                   const Eigen::Vector3d& held_com) noexcept
    : direction_(direction.normalized()),
      peak_(peak),
      ramp_(ramp),
      threshold_(threshold),
      held_com_(held_com) {}

Eigen::Vector3d PullTest::force(double since) const noexcept {
  return direction_ * (peak_ * std::clamp(since / ramp_, 0.0, 1.0));
}

bool PullTest::update(double since, const Eigen::Vector3d& com_in_palm) noexcept {
  if ((com_in_palm - held_com_).norm() > threshold_) {
    moved_ = true;
    return true;
  }
  held_ = force(since).norm();
  return since >= ramp_ - 1e-9;
}

BumpTest::BumpTest(double force, double push, double recover, double radius) noexcept
    : force_(force), push_(push), recover_(recover), point_(0.0, radius, 0.0) {}

Eigen::Vector3d BumpTest::force(double since) const noexcept {
  return since < push_ - 1e-9 ? Eigen::Vector3d(0.0, -force_, 0.0) : Eigen::Vector3d::Zero();
}

bool BumpTest::recovered(const BumpState& end, double max_tilt) noexcept {
  return end.thumb_holds && end.fingers_holding >= 1 && !end.on_table && end.tilt <= max_tilt &&
         end.speed <= kRestSpeed;
}

}  // namespace graspctl::sim
