#pragma once
// Comparing whole trial results, for the tests of trials through the CAN link (on the virtual bus
// and on vcan0 inside qemu): bit for bit, or within stated tolerances where the protocol's
// fixed-point fields make the controller see (slightly) other numbers.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "sim/trial.hpp"

namespace graspctl::test {

// the 2-finger adaptive top grasp of the glue stick that the link tests run [m]
inline TrialSpec glue_stick_spec(double offset_x, double offset_y, std::uint64_t seed) {
  TrialSpec s;
  s.object = "glue_stick";
  s.form = 2;
  s.approach = Approach::kTop;
  s.strategy = Strategy::kAdaptive;
  s.offset_x = offset_x;
  s.offset_y = offset_y;
  s.seed = seed;
  return s;
}

inline bool same_double(double u, double v) {
  // NaN equals NaN, -0 differs from +0
  return std::bit_cast<std::uint64_t>(u) == std::bit_cast<std::uint64_t>(v);
}

// every field of the outcome and the metrics, bit for bit; the differences, named, in why
inline bool same_result(const TrialResult& a, const TrialResult& b, std::string& why) {
  why.clear();
  const TrialMetrics& x = a.metrics;
  const TrialMetrics& y = b.metrics;
  auto num = [&](const char* name, double u, double v) {
    if (same_double(u, v)) return;
    char line[160];
    std::snprintf(line, sizeof line, "%s: %.17g vs %.17g; ", name, u, v);
    why += line;
  };
  if (a.outcome != b.outcome) {
    char line[80];
    std::snprintf(line, sizeof line, "outcome %s vs %s; ", to_string(a.outcome),
                  to_string(b.outcome));
    why += line;
  }
  if (a.failure_reason != b.failure_reason) {
    char line[120];
    std::snprintf(line, sizeof line, "reason %s vs %s; ", a.failure_reason.c_str(),
                  b.failure_reason.c_str());
    why += line;
  }
  if (x.first_contact_finger != y.first_contact_finger) why += "first_contact_finger; ";
  if (x.solver_messages != y.solver_messages) why += "solver_messages; ";
  num("approach_displacement", x.approach_displacement, y.approach_displacement);
  num("approach_tilt", x.approach_tilt, y.approach_tilt);
  num("first_contact_time", x.first_contact_time, y.first_contact_time);
  num("lift_height", x.lift_height, y.lift_height);
  num("hold_slip", x.hold_slip, y.hold_slip);
  num("grasp_tilt", x.grasp_tilt, y.grasp_tilt);
  num("final_tilt", x.final_tilt, y.final_tilt);
  num("lift_rotation", x.lift_rotation, y.lift_rotation);
  num("simulated_time", x.simulated_time, y.simulated_time);
  for (int f = 0; f < kMaxFingers; ++f) {
    const auto i = static_cast<std::size_t>(f);
    char name[32];
    std::snprintf(name, sizeof name, "contact_time[%d]", f);
    num(name, x.contact_time[i], y.contact_time[i]);
    std::snprintf(name, sizeof name, "grasp_force[%d]", f);
    num(name, x.grasp_force[i], y.grasp_force[i]);
  }
  return why.empty();
}

// How far a trial through the CAN protocol may be from the same trial in process. The controller
// sees positions rounded to 0.1 mrad, velocities to 1 mrad/s and torques to 0.1 mNm, and its
// commands are rounded to 0.1 mNm: the contact events move by a few cycles, the object's final
// pose by a fraction of a millimetre and degree, the grasp force by a few per cent.
struct Tolerance {
  double time = 0.010;      // contact times [s]
  double length = 0.0005;   // displacements, lift height, slip [m]
  double angle = 0.010;     // tilts, rotation [rad] (0.6 deg)
  double force = 0.10;      // grasp force, relative [-]
  double duration = 0.050;  // the trial's simulated time [s]
};

// the same outcome and reason, the same finger first, every metric within tol
inline void expect_close_result(const TrialResult& a, const TrialResult& b, const Tolerance& tol,
                                const std::string& what) {
  const TrialMetrics& x = a.metrics;
  const TrialMetrics& y = b.metrics;
  EXPECT_EQ(a.outcome, b.outcome) << what;
  EXPECT_EQ(a.failure_reason, b.failure_reason) << what;
  EXPECT_EQ(x.first_contact_finger, y.first_contact_finger) << what;
  EXPECT_NEAR(x.first_contact_time, y.first_contact_time, tol.time) << what;
  EXPECT_NEAR(x.approach_displacement, y.approach_displacement, tol.length) << what;
  EXPECT_NEAR(x.approach_tilt, y.approach_tilt, tol.angle) << what;
  EXPECT_NEAR(x.lift_height, y.lift_height, tol.length) << what;
  EXPECT_NEAR(x.hold_slip, y.hold_slip, tol.length) << what;
  EXPECT_NEAR(x.grasp_tilt, y.grasp_tilt, tol.angle) << what;
  EXPECT_NEAR(x.final_tilt, y.final_tilt, tol.angle) << what;
  EXPECT_NEAR(x.lift_rotation, y.lift_rotation, tol.angle) << what;
  EXPECT_NEAR(x.simulated_time, y.simulated_time, tol.duration) << what;
  for (int f = 0; f < kMaxFingers; ++f) {
    const auto i = static_cast<std::size_t>(f);
    EXPECT_EQ(std::isnan(x.contact_time[i]), std::isnan(y.contact_time[i])) << what << " f" << f;
    if (!std::isnan(x.contact_time[i]) && !std::isnan(y.contact_time[i])) {
      EXPECT_NEAR(x.contact_time[i], y.contact_time[i], tol.time) << what << " finger " << f;
    }
    EXPECT_EQ(std::isnan(x.grasp_force[i]), std::isnan(y.grasp_force[i])) << what << " f" << f;
    if (!std::isnan(x.grasp_force[i]) && !std::isnan(y.grasp_force[i])) {
      EXPECT_NEAR(x.grasp_force[i], y.grasp_force[i],
                  tol.force * std::max(std::abs(x.grasp_force[i]), 0.1))
          << what << " finger " << f;
    }
  }
}

}  // namespace graspctl::test
