// Controller parameters: the paper's defaults, access by name, and refusal of every invalid value
// with a message that names the parameter.
#include "controller/controller_params.hpp"
#include "controller/contact_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

std::string validate_error(const ControllerParams& p) {
  try {
    p.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerParams, DefaultsAreThePapersAndValid) {
  const ControllerParams p;
  EXPECT_EQ(p.grasp_stiffness, 220.0);
  EXPECT_EQ(p.grasp_damping, 100.0);
  EXPECT_EQ(p.collision_stiffness, 160.0);
  EXPECT_EQ(p.collision_damping, 80.0);
  EXPECT_EQ(p.safe_distance, 0.03);
  EXPECT_EQ(p.cycle_period, 0.001);
  EXPECT_GE(p.torque_feedback_gain, 1.0);
  // the threshold sits well above the sensor noise once averaged over the window
  EXPECT_GT(p.contact_threshold, 5.0 * kTorqueSensorNoise / std::sqrt(p.contact_window));
  EXPECT_NO_THROW(p.validate());
}

TEST(ControllerParams, EveryNameCanBeSetAndRead) {
  const auto names = ControllerParams::names();
  EXPECT_EQ(names.size(), 33u);
  for (std::string_view name : names) {
    ControllerParams p;
    const double before = p.get(name);
    // a value of the right kind for every parameter: counts and modes take whole numbers
    const double value = name == "damping_mode" ? 1.0 - before : before + 1.0;
    p.set(name, value);
    EXPECT_EQ(p.get(name), value) << name;
    // no other parameter changed
    const ControllerParams d;
    for (std::string_view other : names) {
      if (other != name) {
        EXPECT_EQ(p.get(other), d.get(other)) << name << " changed " << other;
      }
    }
  }
  ControllerParams p;
  p.set("damping_mode", 1);
  EXPECT_EQ(p.damping_mode, DampingMode::kGiven);
  p.set("grasp_stiffness", 300);
  EXPECT_EQ(p.grasp_stiffness, 300.0);
  EXPECT_NE(ControllerParams::describe().find("grasp_stiffness"), std::string::npos);
}

TEST(ControllerParams, UnknownNamesListTheValidOnes) {
  ControllerParams p;
  try {
    p.set("grasp_stifness", 1.0);
    FAIL() << "accepted an unknown name";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'grasp_stifness'"), std::string::npos) << msg;
    for (std::string_view name : ControllerParams::names())
      EXPECT_NE(msg.find(std::string(name)), std::string::npos) << name;
  }
  EXPECT_THROW(p.get("nope"), ConfigError);
}

TEST(ControllerParams, WrongKindsOfValueAreRefusedOnSet) {
  ControllerParams p;
  EXPECT_THROW(p.set("contact_window", 2.5), ConfigError);
  EXPECT_THROW(p.set("damping_mode", 2.0), ConfigError);
  EXPECT_THROW(p.set("grasp_stiffness", std::numeric_limits<double>::quiet_NaN()), ConfigError);
  EXPECT_THROW(p.set("closing_speed", std::numeric_limits<double>::infinity()), ConfigError);
  try {
    p.set("contact_debounce", 0.5);
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("contact_debounce"), std::string::npos);
  }
}

TEST(ControllerParams, InvalidValuesAreRefusedNamingTheParameter) {
  struct Case {
    const char* name;
    double value;
  };
  const Case cases[] = {
      {"grasp_stiffness", 0.0},
      {"grasp_stiffness", -220.0},
      {"grasp_damping", -1.0},
      {"grasp_damping_ratio", -0.1},
      {"collision_stiffness", -1.0},
      {"collision_damping", -80.0},
      {"collision_damping_ratio", -1.0},
      {"safe_distance", 0.0},
      {"safe_distance", 0.5},
      {"cycle_period", 0.0},
      {"cycle_period", 0.1},
      {"contact_threshold", 0.0},
      {"contact_window", 0.0},
      {"contact_window", 65.0},
      {"contact_debounce", 0.0},
      {"torque_feedback_gain", 0.9},
      {"torque_feedback_gain", 2.0},
      {"impedance_stiffness", 0.0},
      {"impedance_damping", -1.0},
      {"closing_speed", 0.0},
      {"closing_speed", 2.0},
      {"squeeze_depth", -0.01},
      {"joint_stiffness", 0.0},
      {"joint_damping", -0.1},
      {"compliant_damping", -0.1},
      {"contact_preload", -0.01},
      {"contact_preload", 0.1},
      {"squeeze", -0.01},
      {"squeeze", 0.2},
      {"squeeze_time", -1.0},
      {"squeeze_torque_share", 0.05},
      {"squeeze_torque_share", 11.0},
      {"drawing_speed", -0.1},
      {"drawing_speed", 5.0},
  };
  for (const Case& c : cases) {
    ControllerParams p;
    p.set(c.name, c.value);
    const std::string msg = validate_error(p);
    EXPECT_NE(msg.find(std::string("controller parameter ") + c.name + ":"), std::string::npos)
        << c.name << "=" << c.value << " gave '" << msg << "'";
    EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
  }
  // a NaN put in directly (not through set) is caught as well
  ControllerParams p;
  p.impedance_damping = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate_error(p).find("impedance_damping"), std::string::npos);
}

}  // namespace
}  // namespace graspctl
