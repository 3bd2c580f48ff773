// The registry of a trial's named parameters: every controller parameter under controller.NAME
// with the controller's own range, the world's, the script's and the object's parameters, each
// with a default inside its range; lookups, refusals that name the parameter, the value and the
// range, overrides that land on their targets only, and docs/parameters.md listing them all.
#include "sim/trial_parameters.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

std::string error_of(std::string_view name, double value) {
  try {
    check_trial_parameter(name, value);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TrialParameters, EveryControllerParameterIsThereWithItsOwnRange) {
  const ControllerParams defaults;
  for (const ControllerParamInfo& c : ControllerParams::info()) {
    const std::string name = "controller." + std::string(c.name);
    const TrialParameter* p = find_trial_parameter(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(find_trial_parameter(c.name), p) << "a bare name is the controller's";
    EXPECT_EQ(p->group, ParameterGroup::kController);
    EXPECT_TRUE(p->on_hand());
    EXPECT_EQ(p->range.text(), c.range.text()) << name;
    EXPECT_EQ(p->unit, c.unit);
    EXPECT_EQ(p->whole, c.whole);
    ASSERT_TRUE(p->default_value.has_value());
    EXPECT_EQ(*p->default_value, defaults.get(c.name)) << name;
  }
  EXPECT_EQ(ControllerParams::info().size(), ControllerParams::names().size());
}

TEST(TrialParameters, TheWorldTheScriptAndTheObjectAreThereAndNoCriterion) {
  for (const char* name :
       {"physics.step", "physics.table_friction", "physics.finger_contact_stiffness",
        "physics.finger_contact_damping", "physics.finger_patch_radius",
        "physics.finger_rolling_resistance", "trial.squeeze_wait", "trial.lift_time",
        "trial.hold_time", "trial.torque_noise", "trial.placement_jitter", "trial.friction_spread",
        "trial.closing_timeout", "object.friction", "object.mass"}) {
    const TrialParameter* p = find_trial_parameter(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_FALSE(p->on_hand()) << name;
    EXPECT_FALSE(p->source.empty()) << name;
  }
  for (const char* name : {"trial.min_lift_fraction", "trial.max_tilt", "trial.max_lift_rotation",
                           "trial.max_hold_slip"}) {
    EXPECT_EQ(find_trial_parameter(name), nullptr) << name;
    EXPECT_NE(error_of(name, 0.1).find("success criterion"), std::string::npos)
        << error_of(name, 0.1);
  }
  // the defaults are the structs' own
  EXPECT_EQ(*find_trial_parameter("physics.table_friction")->default_value,
            sim::PhysicsParams{}.table_friction);
  EXPECT_EQ(*find_trial_parameter("trial.hold_time")->default_value, TrialOptions{}.hold_time);
  EXPECT_FALSE(find_trial_parameter("object.mass")->default_value.has_value());
}

TEST(TrialParameters, NamesAreUniqueAndEveryDefaultIsInItsRange) {
  std::set<std::string> names;
  for (const TrialParameter& p : trial_parameters()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " twice";
    EXPECT_EQ(p.name.rfind(std::string(to_string(p.group)) + ".", 0), 0u) << p.name;
    EXPECT_LT(p.range.min, p.range.max) << p.name;
    EXPECT_TRUE(std::isfinite(p.range.min) && std::isfinite(p.range.max)) << p.name;
    EXPECT_FALSE(p.source.empty()) << p.name;
    EXPECT_FALSE(p.meaning.empty()) << p.name;
    if (p.default_value) {
      EXPECT_TRUE(p.range.contains(*p.default_value)) << p.name << " = " << *p.default_value;
      EXPECT_NO_THROW(check_trial_parameter(p.name, *p.default_value)) << p.name;
    }
  }
  // the object's parameters hold every catalogue entry's own value
  for (const ObjectModel& o : ObjectCatalogue::default_catalogue().objects()) {
    EXPECT_TRUE(find_trial_parameter("object.friction")->range.contains(o.friction)) << o.id;
    EXPECT_TRUE(find_trial_parameter("object.mass")->range.contains(o.mass)) << o.id;
  }
}

TEST(TrialParameters, RangeEndsAreOpenOrClosedAsDeclared) {
  const ParameterRange half_open{1.0, 2.0, false, true};
  EXPECT_TRUE(half_open.contains(1.0));
  EXPECT_FALSE(half_open.contains(2.0));
  EXPECT_FALSE(half_open.contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(half_open.text(), "[1, 2)");
  EXPECT_EQ((ParameterRange{0.0, 0.05, true, false}.text()), "(0, 0.05]");
  // at the ends of real parameters
  EXPECT_NO_THROW(check_trial_parameter("controller.torque_feedback_gain", 1.0));
  EXPECT_THROW(check_trial_parameter("controller.torque_feedback_gain", 2.0), ConfigError);
  EXPECT_THROW(check_trial_parameter("controller.closing_speed", 0.0), ConfigError);
  EXPECT_NO_THROW(check_trial_parameter("controller.closing_speed", 1.0));
  EXPECT_NO_THROW(check_trial_parameter("physics.finger_patch_radius", 0.0));
}

TEST(TrialParameters, RefusalsNameTheParameterTheValueAndTheRange) {
  struct Case {
    std::string name;
    double value;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"physics.table_friction",
       2.0,
       {"physics.table_friction", "2 is outside its range [0.05, 1.5]"}},
      {"object.mass", 0.001, {"object.mass", "0.001", "[0.005, 2] kg"}},
      {"safe_distance", 0.5, {"controller.safe_distance", "0.5", "(0, 0.2) m"}},
      {"controller.contact_window", 2.5, {"controller.contact_window", "whole number", "2.5"}},
      {"trial.hold_time", std::numeric_limits<double>::infinity(), {"trial.hold_time", "finite"}},
      {"physics.table_frction",
       0.5,
       {"'physics.table_frction'", "unknown", "physics.table_friction"}},
      {"colour.red", 1.0, {"unknown group 'colour'"}},
      {"no_such_gain", 1.0, {"'no_such_gain'", "closing_speed"}},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(c.name, c.value);
    for (const std::string& part : c.expect)
      EXPECT_NE(msg.find(part), std::string::npos) << c.name << ": '" << part << "' in " << msg;
  }
}

TEST(TrialParameters, OverridesLandOnTheirTargetsOnly) {
  ControllerParams controller;
  sim::PhysicsParams physics;
  TrialOptions options;
  ObjectModel object = ObjectCatalogue::default_catalogue().get("glue_stick");
  const ParameterValues values = {{"closing_speed", 0.08},
                                  {"controller.grasp_stiffness", 300.0},
                                  {"physics.table_friction", 0.3},
                                  {"trial.hold_time", 2.0},
                                  {"object.mass", 0.2},
                                  {"object.friction", 0.4}};
  apply_trial_parameters(values, {&controller, &physics, &options, &object});
  EXPECT_EQ(controller.closing_speed, 0.08);
  EXPECT_EQ(controller.grasp_stiffness, 300.0);
  EXPECT_EQ(physics.table_friction, 0.3);
  EXPECT_EQ(options.hold_time, 2.0);
  EXPECT_EQ(object.mass, 0.2);
  EXPECT_EQ(object.friction, 0.4);
  // the rest is untouched
  EXPECT_EQ(physics.finger_contact_stiffness, sim::PhysicsParams{}.finger_contact_stiffness);
  EXPECT_EQ(options.lift_time, TrialOptions{}.lift_time);
  EXPECT_EQ(options.physics.table_friction, sim::PhysicsParams{}.table_friction);
  // a missing target's overrides are checked, not applied
  ControllerParams only;
  apply_trial_parameters(values, {&only});
  EXPECT_EQ(only.closing_speed, 0.08);
  EXPECT_THROW(apply_trial_parameters({{"physics.table_friction", 9.0}}, {&only}), ConfigError);
  // the names only a simulated world honours
  EXPECT_EQ(world_parameters(values),
            (std::vector<std::string>{"physics.table_friction", "trial.hold_time", "object.mass",
                                      "object.friction"}));
  EXPECT_TRUE(world_parameters({{"closing_speed", 0.1}, {"controller.squeeze", 0.01}}).empty());
}

// docs/parameters.md is the user's table: every parameter's row as the registry has it (default,
// range, unit, whether a hand honours it, meaning and the source of the range)
TEST(TrialParameters, TheDocsListEveryParameterAsTheRegistryHasIt) {
  std::ifstream in(std::string(GRASPCTL_DATA_DIR) + "/../docs/parameters.md");
  ASSERT_TRUE(in) << "docs/parameters.md";
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  for (const TrialParameter& p : trial_parameters()) {
    const std::string row =
        fmt::format("| `{}` | {} | {} | {} | {} | {} | {} |", p.name,
                    p.default_value ? fmt::format("{}", *p.default_value) : "catalogue",
                    p.range.text(), p.unit, p.on_hand() ? "yes" : "no", p.meaning, p.source);
    EXPECT_NE(docs.find(row), std::string::npos) << "docs/parameters.md lacks the row " << row;
  }
}

}  // namespace
}  // namespace graspctl
