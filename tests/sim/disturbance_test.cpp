// The disturbance tests' own logic, without physics: the pull's ramp and the force it reports
// held, the bump's push and its recovery rule, and the parameters' defaults and checks.
#include "sim/disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

TEST(Disturbance, KindsReadBackAndDirectionsAreTheSixAxes) {
  for (DisturbanceKind k :
       {DisturbanceKind::kNone, DisturbanceKind::kPull6, DisturbanceKind::kBump})
    EXPECT_EQ(parse_disturbance_kind(to_string(k)), k);
  EXPECT_FALSE(parse_disturbance_kind("pull").has_value());
  EXPECT_FALSE(parse_disturbance_kind("").has_value());
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d d = pull_direction(k);
    EXPECT_DOUBLE_EQ(d.norm(), 1.0);
    EXPECT_DOUBLE_EQ(d(k / 2), k % 2 == 0 ? 1.0 : -1.0) << kPullDirections[k];
    EXPECT_EQ(kPullDirections[k].substr(1), std::string(1, "xyz"[k / 2]));
  }
}

TEST(Disturbance, ParamsTakeTheKindsDefaultsAndRefuseOutOfRangeNamingTheField) {
  DisturbanceParams d;
  d.kind = DisturbanceKind::kPull6;
  EXPECT_DOUBLE_EQ(d.weights(), DisturbanceParams::kPullPeak);
  EXPECT_DOUBLE_EQ(d.ramp_or_push(), DisturbanceParams::kPullRamp);
  d.kind = DisturbanceKind::kBump;
  EXPECT_DOUBLE_EQ(d.weights(), DisturbanceParams::kBumpForce);
  EXPECT_DOUBLE_EQ(d.ramp_or_push(), DisturbanceParams::kBumpPush);
  d.magnitude = 7.0;
  d.duration = 0.05;
  EXPECT_DOUBLE_EQ(d.weights(), 7.0);
  EXPECT_DOUBLE_EQ(d.ramp_or_push(), 0.05);
  EXPECT_NO_THROW(d.validate());
  const auto refused = [](DisturbanceParams p, const char* field) {
    try {
      p.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  DisturbanceParams bad = d;
  bad.magnitude = 1000.0;
  EXPECT_TRUE(refused(bad, "magnitude"));
  bad = d;
  bad.magnitude = std::nan("");
  EXPECT_TRUE(refused(bad, "magnitude"));
  bad = d;
  bad.duration = -1.0;
  EXPECT_TRUE(refused(bad, "duration"));
  bad = d;
  bad.move_threshold = 0.0;
  EXPECT_TRUE(refused(bad, "move_threshold"));
  bad = d;
  bad.recover_time = 20.0;
  EXPECT_TRUE(refused(bad, "recover_time"));
}

// a pull's force rises linearly to its peak along its direction; an object that never moves is
// held to the peak and the test ends with the ramp; one that moves at a cycle was held to the
// force of the cycle before (seeded, many random ramps)
TEST(Disturbance, APullReportsTheLastForceHeldBeforeTheObjectMoved) {
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d dir = pull_direction(n % 6);
    const double peak = 0.1 + 20.0 * unit(rng);
    const double ramp = 0.1 + 2.0 * unit(rng);
    const double dt = 0.001;
    const Eigen::Vector3d held(0.01, 0.02, -0.05);
    const int moves_at = unit(rng) < 0.3 ? -1 : static_cast<int>(unit(rng) * ramp / dt);
    sim::PullTest test(dir, peak, ramp, 0.005, held);
    double last_held = 0.0;
    int cycles = 0;
    for (double since = 0.0;; since += dt, ++cycles) {
      const Eigen::Vector3d f = test.force(since);
      EXPECT_NEAR(f.dot(dir), peak * std::min(1.0, since / ramp), 1e-9);
      EXPECT_NEAR((f - f.dot(dir) * dir).norm(), 0.0, 1e-12);
      const bool moved = cycles == moves_at;
      const Eigen::Vector3d com = held + (moved ? Eigen::Vector3d(0, 0, 0.006) : dir * 0.004);
      if (test.update(since, com)) break;
      last_held = f.norm();
      ASSERT_LT(cycles, 100000);
    }
    if (moves_at < 0) {
      EXPECT_FALSE(test.moved());
      EXPECT_NEAR(test.held_force(), peak, 1e-9);
    } else {
      EXPECT_TRUE(test.moved());
      EXPECT_EQ(cycles, moves_at);
      EXPECT_DOUBLE_EQ(test.held_force(), last_held);
    }
  }
}

TEST(Disturbance, ABumpPushesAcrossTheClosingDirectionThenWaits) {
  sim::BumpTest bump(2.0, 0.02, 0.5, 0.015);
  EXPECT_NEAR((bump.force(0.0) - Eigen::Vector3d(0, -2.0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((bump.force(0.019) - Eigen::Vector3d(0, -2.0, 0)).norm(), 0.0, 1e-12);
  EXPECT_TRUE(bump.force(0.02).isZero());
  EXPECT_NEAR((bump.point() - Eigen::Vector3d(0, 0.015, 0)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(bump.over(0.5));
  EXPECT_TRUE(bump.over(0.52));

  sim::BumpState held;
  held.thumb_holds = true;
  held.fingers_holding = 1;
  held.tilt = 0.1;
  held.speed = 0.001;
  EXPECT_TRUE(sim::BumpTest::recovered(held, 0.26));
  // each of these alone means the grasp did not recover
  const std::function<void(sim::BumpState&)> breaks[] = {
      [](sim::BumpState& s) { s.thumb_holds = false; },
      [](sim::BumpState& s) { s.fingers_holding = 0; },
      [](sim::BumpState& s) { s.on_table = true; },
      [](sim::BumpState& s) { s.tilt = 0.3; },
      [](sim::BumpState& s) { s.speed = 0.1; },
  };
  for (const auto& broken : breaks) {
    sim::BumpState s = held;
    broken(s);
    EXPECT_FALSE(sim::BumpTest::recovered(s, 0.26));
  }
}

}  // namespace
}  // namespace graspctl
