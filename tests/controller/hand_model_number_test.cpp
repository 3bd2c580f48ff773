// The hand model reader's numbers, over seeded random and adversarial values: every number of
// the shipped hand file (lengths, masses, inertias, limits, mountings, forms) either takes
// exactly the value its literal denotes or is refused naming its line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "tests/controller/property.hpp"
#include "tests/support/number_literals.hpp"

namespace graspctl::test {
namespace {

// every value of the model, exactly (hexadecimal floats)
std::string projection(const HandModel& m) {
  std::string out = fmt::format("{} palm {:a} {:a} {:a} {:a}\n", m.name(), m.palm().size.x(),
                                m.palm().size.y(), m.palm().size.z(), m.palm().mass);
  const auto add = [&out](const auto& values) {
    for (double v : values)
      out += fmt::format(" {:a}", v);
    out += "\n";
  };
  for (const FingerModel& f : m.fingers()) {
    out += f.name + (f.is_thumb ? " thumb" : "");
    add(std::vector<double>(f.palm_T_base.matrix().data(), f.palm_T_base.matrix().data() + 16));
    for (const JointLimits& j : f.joints)
      add(std::vector<double>{j.lower, j.upper, j.max_torque, j.max_velocity, j.armature,
                              j.damping});
    for (const LinkModel& l : f.links)
      add(std::vector<double>{l.length, l.radius, l.mass, l.com, l.inertia.x(), l.inertia.y(),
                              l.inertia.z()});
    add(std::vector<double>{f.tip_radius, f.distal_coupling, f.friction});
  }
  for (const FingerForm& form : m.forms())
    out += fmt::format("form {} {}\n", form.id, fmt::join(form.fingers, ","));
  return out;
}

ReadResult read_hand(const std::string& text) {
  try {
    return {true, projection(HandModel::from_toml(text, "h.toml"))};
  } catch (const Error& e) {
    return {false, e.what()};
  }
}

TEST(HandModelNumbersProperty, EveryNumberIsItsValueOrRefusedAtItsLine) {
  std::ifstream in(std::string(GRASPCTL_DATA_DIR) + "/hands/dlr_hit2.toml");
  std::ostringstream text;
  text << in.rdbuf();
  const int cases = testing::property_cases(400);
  const int accepted = check_number_property(text.str(), "h.toml", read_hand, cases, 53);
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, cases);
}

}  // namespace
}  // namespace graspctl::test
