// The hand model: the shipped five-finger hand, its forms and limits, and the refusal of malformed
// or incomplete model files with a message that names the field.
#include "controller/hand_model.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "controller/errors.hpp"
#include "controller/hand_state.hpp"
#include "protocol/data_files.hpp"

namespace graspctl {
namespace {

std::string shipped_text() {
  std::ifstream in(std::filesystem::path(GRASPCTL_DATA_DIR) / "hands" / "dlr_hit2.toml");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// replaces the first occurrence of from (which must exist) in the shipped file's text
std::string edited(const std::string& from, const std::string& to) {
  std::string text = shipped_text();
  auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// the error message of loading text, or "" when it loads
std::string load_error(const std::string& text) {
  try {
    HandModel::from_toml(text, "test.toml");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(HandModel, ShippedHandHasFiveFingersAndTheThumbOpposes) {
  const HandModel& m = default_hand_model();
  ASSERT_EQ(m.finger_count(), 5);
  EXPECT_EQ(m.dof_count(), 15);
  EXPECT_EQ(m.joint_count(), 20);
  EXPECT_EQ(m.finger(m.thumb()).name, "thumb");
  EXPECT_NEAR(m.open_gap(), 0.120, 1e-12);  // the paper: 120 mm between the fingertips
  // the thumb flexes towards the fingers (palm +x) and the fingers towards the thumb
  const Eigen::Vector3d thumb_x = m.finger(m.thumb()).palm_T_base.linear().col(0);
  EXPECT_GT(thumb_x.x(), 0.5);
  for (int i = 0; i < m.finger_count(); ++i) {
    if (i == m.thumb()) continue;
    const Eigen::Vector3d x = m.finger(i).palm_T_base.linear().col(0);
    EXPECT_LT(x.x(), -0.5) << m.finger(i).name;
  }
  // the thumb sits closest to the index finger
  const Eigen::Vector3d thumb_p = m.finger(m.thumb()).palm_T_base.translation();
  const double to_index =
      (m.finger(m.finger_index("index")).palm_T_base.translation() - thumb_p).norm();
  for (const char* other : {"middle", "ring", "little"}) {
    EXPECT_LT(to_index,
              (m.finger(m.finger_index(other)).palm_T_base.translation() - thumb_p).norm());
  }
  EXPECT_GT(m.total_mass(), 1.0);
  EXPECT_LT(m.total_mass(), 2.0);
}

TEST(HandModel, FormsHaveTheRightFingers) {
  const HandModel& m = default_hand_model();
  auto names = [&](int id) {
    std::string out;
    for (int f : m.form(id).fingers)
      out += m.finger(f).name + " ";
    return out;
  };
  EXPECT_EQ(names(2), "thumb index ");
  EXPECT_EQ(names(3), "thumb index middle ");
  EXPECT_EQ(names(5), "thumb index middle ring little ");
  for (int id : {2, 3, 5}) {
    EXPECT_TRUE(m.has_form(id));
    EXPECT_EQ(static_cast<int>(m.form(id).fingers.size()) * kDofPerFinger, id * 3);
  }
  EXPECT_FALSE(m.has_form(4));
  EXPECT_THROW(m.form(4), ConfigError);
  try {
    m.form(4);
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("2, 3, 5"), std::string::npos) << e.what();
  }
}

TEST(HandModel, JointLimitsMatchThePublishedHand) {
  const HandModel& m = default_hand_model();
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (const FingerModel& f : m.fingers()) {
    EXPECT_NEAR(f.joints[0].lower, -15 * kDeg, 1e-12);
    EXPECT_NEAR(f.joints[0].upper, 15 * kDeg, 1e-12);
    EXPECT_NEAR(f.joints[1].lower, 0.0, 1e-12);
    EXPECT_NEAR(f.joints[1].upper, 85 * kDeg, 1e-12);
    EXPECT_NEAR(f.joints[2].upper, 65 * kDeg, 1e-12);
    EXPECT_NEAR(f.links[0].length, 0.055, 1e-12);
    EXPECT_NEAR(f.links[1].length, 0.025, 1e-12);
    EXPECT_DOUBLE_EQ(f.distal_coupling, 1.0);
    for (const JointLimits& j : f.joints)
      EXPECT_GT(j.max_torque, 0.0);
  }
}

// property: clamping never leaves a torque beyond its limit, and leaves torques inside untouched
TEST(HandModel, ClampingRespectsEveryTorqueLimit) {
  const HandModel& m = default_hand_model();
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> tau(-3.0, 3.0);
  for (int trial = 0; trial < 10000; ++trial) {
    TorqueCommand cmd;
    cmd.finger_count = m.finger_count();
    for (int f = 0; f < m.finger_count(); ++f)
      for (int j = 0; j < kDofPerFinger; ++j)
        cmd.tau(j, f) = tau(rng);
    const TorqueCommand before = cmd;
    const int clamped = clamp_to_limits(m, cmd);
    int expected = 0;
    for (int f = 0; f < m.finger_count(); ++f) {
      for (int j = 0; j < kDofPerFinger; ++j) {
        const double limit = m.finger(f).joints[static_cast<std::size_t>(j)].max_torque;
        ASSERT_LE(std::abs(cmd.tau(j, f)), limit);
        if (std::abs(before.tau(j, f)) > limit) {
          ++expected;
          ASSERT_DOUBLE_EQ(std::abs(cmd.tau(j, f)), limit);
          ASSERT_EQ(cmd.tau(j, f) > 0, before.tau(j, f) > 0);
        } else {
          ASSERT_EQ(cmd.tau(j, f), before.tau(j, f));
        }
      }
    }
    ASSERT_EQ(clamped, expected);
  }
  TorqueCommand nan_cmd;
  nan_cmd.finger_count = m.finger_count();
  nan_cmd.tau(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(clamp_to_limits(m, nan_cmd), 1);
  EXPECT_EQ(nan_cmd.tau(1, 2), 0.0);
}

TEST(HandModel, MalformedFilesAreRefusedNamingTheField) {
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"length = 0.055", "length = -0.055",
       "finger_defaults.links.proximal.length: expected a positive"},
      {"length = 0.055", "lenght = 0.055", "lenght: unknown field"},
      {"mass = 1.20", "mass = \"heavy\"", "palm.mass: expected a number"},
      {"open_gap = ", "open_distance = 0.138 #", "open_distance: replaced by open_gap"},
      {"open_gap = ", "# open_gap = ", "open_gap: missing"},
      {"upper_deg = 85.0", "upper_deg = -5.0",
       "base_flexion.lower_deg: must be below upper_deg (found 0 and -5 deg)"},
      {"max_torque = 1.0", "max_torque = 0.0", "base_flexion.max_torque"},
      {"inertia = [6.26e-6, 6.26e-6, 9.32e-7]", "inertia = [6.26e-6, 6.26e-6]",
       "inertia: expected an array of 3"},
      {"inertia = [6.26e-6, 6.26e-6, 9.32e-7]", "inertia = [1e-6, 1e-6, 9e-6]",
       "triangle inequality"},
      {"thumb = true\n", "", "no finger is marked as the thumb"},
      {"fingers = [\"thumb\", \"index\", \"middle\"]",
       "fingers = [\"thumb\", \"index\", \"pinky\"]", "no finger is called 'pinky'"},
      {"fingers = [\"thumb\", \"index\"]", "fingers = [\"index\", \"thumb\"]",
       "thumb must come first"},
      {"id = 2", "id = 4", "forms[4]"},
      {"position = [-0.020, 0.035, 0.0]", "position = [-0.020, 0.025]", "fingers[0].position"},
      // found by the hand_model fuzz target: a NaN in a mount was accepted and gave NaN fingertips
      {"position = [0.040, 0.015, 0.0]", "position = [0.040, 0.015, nan]",
       "fingers[2].position: element 2: expected a finite number, found nan"},
      {"rpy_deg = [0.0, -35.0, 0.0]", "rpy_deg = [inf, -35.0, 0.0]",
       "fingers[0].rpy_deg: element 0: expected a finite number, found inf"},
      {"inertia = [6.26e-6, 6.26e-6, 9.32e-7]", "inertia = [6.26e-6, -nan, 9.32e-7]",
       "inertia: element 1: expected a finite number"},
      {"size = [0.090, 0.110, 0.030]", "size = [0.090, 0.110, inf]",
       "palm.size: element 2: expected a finite number, found inf"},
      {"name = \"index\"", "name = \"thumb\"", "fingers[1].name: 'thumb' names two fingers"},
      {"[palm]", "[palm", "test.toml:"},
  };
  for (const Case& c : cases) {
    const std::string msg = load_error(edited(c.from, c.to));
    EXPECT_NE(msg.find(c.expect), std::string::npos)
        << "edit '" << c.from << "' -> '" << c.to << "' gave: '" << msg << "'";
    EXPECT_NE(msg.find("test.toml"), std::string::npos) << msg;
  }
}

TEST(HandModel, ErrorsNameTheLine) {
  const std::string text = edited("length = 0.055", "length = \"long\"");
  const std::string msg = load_error(text);
  // the proximal length sits on this line of the edited text
  const auto pos = text.find("length = \"long\"");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
  EXPECT_NE(msg.find(fmt::format("test.toml:{}:", line)), std::string::npos) << msg;
}

// the checks of the model as a whole name the line of the field they refuse: in the finger's
// own table where it sets the field, else in finger_defaults, from which it inherits it
TEST(HandModel, ModelChecksNameTheLineOfTheField) {
  struct Case {
    std::string from, to, field;
  };
  const Case cases[] = {
      {"lower_deg = 0.0", "lower_deg = 90.0", "fingers[thumb].joints.base_flexion.lower_deg"},
      {"tip_radius = 0.009", "tip_radius = -0.009", "fingers[thumb].tip_radius"},
      {"name = \"little\"\n", "name = \"little\"\ntip_radius = 0.2\n",
       "fingers[little].tip_radius"},
      {"id = 2", "id = 0", "forms[0].id"},
  };
  for (const Case& c : cases) {
    const std::string text = edited(c.from, c.to);
    const std::string msg = load_error(text);
    const auto pos = text.find(c.to.substr(c.to.rfind('\n', c.to.size() - 2) + 1));
    ASSERT_NE(pos, std::string::npos) << c.to;
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
    EXPECT_NE(msg.find(fmt::format("test.toml:{}: {}", line, c.field)), std::string::npos)
        << "edit '" << c.from << "' -> '" << c.to << "' gave: '" << msg << "'";
  }
}

TEST(HandModel, PerFingerOverridesApply) {
  const std::string text = edited("name = \"little\"\n",
                                  "name = \"little\"\ntip_radius = 0.007\n"
                                  "links.proximal.length = 0.045\n");
  const HandModel m = HandModel::from_toml(text, "test.toml");
  const FingerModel& little = m.finger(m.finger_index("little"));
  EXPECT_DOUBLE_EQ(little.tip_radius, 0.007);
  EXPECT_DOUBLE_EQ(little.links[0].length, 0.045);
  EXPECT_DOUBLE_EQ(little.links[0].mass, 0.023);  // the rest still comes from the defaults
  EXPECT_DOUBLE_EQ(m.finger(m.finger_index("ring")).links[0].length, 0.055);
}

TEST(HandModel, MissingFileIsAClearError) {
  try {
    HandModel::from_file("/nonexistent/hand.toml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hand.toml"), std::string::npos);
  }
}

}  // namespace
}  // namespace graspctl
