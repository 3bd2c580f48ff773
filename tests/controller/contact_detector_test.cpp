// Contact detection from the joint torque sensors: robust against the sensor's noise in
// free motion, and a step of external torque of three times the noise is declared within the
// stated latency.
#include "controller/contact_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "tests/controller/property.hpp"

namespace graspctl {
namespace {

using testing::property_cases;

constexpr double kNoise = kTorqueSensorNoise;  // sensor noise sigma [Nm]

ContactDetector default_detector() {
  const ControllerParams p;
  return ContactDetector(kMaxFingers, p.contact_threshold, p.contact_window, p.contact_debounce);
}

// property: 100,000 cycles of free motion (commands varying, readings = command + noise) never
// declare a contact on any of the 15 joints
TEST(ContactDetector, NoFalseContactInFreeMotionWithSensorNoise) {
  ContactDetector det = default_detector();
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, kNoise);
  FingerMatrix cmd = FingerMatrix::Zero();
  const int cycles = std::max(100000, property_cases(100000));
  double largest = 0.0;
  for (int c = 0; c < cycles; ++c) {
    // a smoothly varying command, as in a closing motion
    for (int f = 0; f < kMaxFingers; ++f)
      for (int j = 0; j < kDofPerFinger; ++j)
        cmd(j, f) = 0.3 * std::sin(1e-3 * c * (1 + j + f));
    FingerMatrix meas = cmd;
    for (int f = 0; f < kMaxFingers; ++f)
      for (int j = 0; j < kDofPerFinger; ++j)
        meas(j, f) += noise(rng);
    det.update(meas, cmd, c * 1e-3);
    largest = std::max(largest, det.filtered_torque().cwiseAbs().maxCoeff());
    ASSERT_EQ(det.contact_count(), 0) << "false contact at cycle " << c;
  }
  // the smoothed noise stayed well below the threshold
  EXPECT_LT(largest, ControllerParams{}.contact_threshold);
  EXPECT_GT(largest, 0.5 * kNoise);
}

// property: a step of three sigma on any one joint is declared within the stated bound
TEST(ContactDetector, ThreeSigmaStepIsDetectedWithinTheStatedLatency) {
  std::mt19937_64 rng(19);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::uniform_int_distribution<int> joint(0, kDofPerFinger - 1);
  std::uniform_int_distribution<int> finger(0, kMaxFingers - 1);
  std::uniform_int_distribution<int> start(20, 200);
  int worst = 0;
  long total = 0;
  const int trials = property_cases(2000);
  for (int t = 0; t < trials; ++t) {
    ContactDetector det = default_detector();
    const int fj = joint(rng);
    const int ff = finger(rng);
    const double sign = t % 2 == 0 ? 1.0 : -1.0;
    const int step_at = start(rng);
    int detected = -1;
    for (int c = 0; c < step_at + 100 && detected < 0; ++c) {
      FingerMatrix meas = FingerMatrix::Zero();
      for (int f = 0; f < kMaxFingers; ++f)
        for (int j = 0; j < kDofPerFinger; ++j)
          meas(j, f) = noise(rng);
      if (c >= step_at) meas(fj, ff) += sign * 3.0 * kNoise;
      det.update(meas, FingerMatrix::Zero(), c * 1e-3);
      if (det.contact_count() > 0) {
        ASSERT_GE(c, step_at) << "declared before the step";
        ASSERT_TRUE(det.in_contact(ff)) << "declared on the wrong finger";
        // the cycle of the step itself counts as the first: latency in cycles after it
        detected = c - step_at + 1;
        EXPECT_NEAR(det.contact_time(ff), c * 1e-3, 1e-12);
        EXPECT_LE(det.onset_time(ff), det.contact_time(ff));
      }
    }
    ASSERT_GT(detected, 0) << "trial " << t << " never detected the step";
    ASSERT_LE(detected, det.latency_bound_cycles()) << "trial " << t;
    worst = std::max(worst, detected);
    total += detected;
  }
  std::printf("3-sigma step detected after %.2f cycles on average, %d at worst (bound %d)\n",
              static_cast<double>(total) / trials, worst,
              default_detector().latency_bound_cycles());
  EXPECT_EQ(default_detector().latency_bound_cycles(), 21);
}

TEST(ContactDetector, ContactIsLatchedPerFingerUntilReset) {
  ContactDetector det(2, 0.02, 4, 2);
  FingerMatrix meas = FingerMatrix::Zero();
  meas(1, 1) = 0.1;
  for (int c = 0; c < 10; ++c)
    det.update(meas, FingerMatrix::Zero(), c * 1e-3);
  EXPECT_TRUE(det.in_contact(1));
  EXPECT_FALSE(det.in_contact(0));
  EXPECT_EQ(det.contact_count(), 1);
  // the first sample above the threshold: the average of 0.1 over 4 is 0.025 after one cycle
  EXPECT_NEAR(det.onset_time(1), 0.0, 1e-12);
  EXPECT_NEAR(det.contact_time(1), 1e-3, 1e-12);
  // the estimate is measured minus commanded: the same reading with that command is no contact
  meas.setZero();
  for (int c = 10; c < 30; ++c)
    det.update(meas, FingerMatrix::Zero(), c * 1e-3);
  EXPECT_TRUE(det.in_contact(1));
  det.reset();
  EXPECT_FALSE(det.in_contact(1));
  EXPECT_TRUE(std::isnan(det.contact_time(1)));
  FingerMatrix cmd = FingerMatrix::Zero();
  cmd(1, 1) = 0.5;
  meas(1, 1) = 0.5;
  for (int c = 0; c < 30; ++c)
    det.update(meas, cmd, c * 1e-3);
  EXPECT_EQ(det.contact_count(), 0);
  EXPECT_NEAR(det.external_torque()(1, 1), 0.0, 1e-15);
  // a non-finite reading is skipped, not averaged in
  meas(0, 0) = std::numeric_limits<double>::quiet_NaN();
  det.update(meas, cmd, 0.1);
  EXPECT_TRUE(det.filtered_torque().allFinite());
}

TEST(ContactDetector, InvalidSettingsAreRefusedNamingTheParameter) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([] { ContactDetector(5, 0.0, 8, 3); }).find("contact_threshold"),
            std::string::npos);
  EXPECT_NE(message([] { ContactDetector(5, 0.02, 0, 3); }).find("contact_window"),
            std::string::npos);
  EXPECT_NE(
      message([] { ContactDetector(5, 0.02, kMaxContactWindow + 1, 3); }).find("contact_window"),
      std::string::npos);
  EXPECT_NE(message([] { ContactDetector(5, 0.02, 8, 0); }).find("contact_debounce"),
            std::string::npos);
  EXPECT_THROW(ContactDetector(6, 0.02, 8, 3), ConfigError);
}

}  // namespace
}  // namespace graspctl
