// The object catalogue: the shipped objects and the refusal of malformed entries with a message
// that names the line and the field.
#include "protocol/object_catalogue.hpp"

#include <gtest/gtest.h>

#include <string>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

// the error message of loading text, or "" when it loads
std::string load_error(const std::string& text) {
  try {
    ObjectCatalogue::from_toml(text, "test.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kGood = R"(
[[objects]]
id = "thing"
shape = "cylinder"
diameter_mm = 30
height_mm = 100
mass_g = 40
friction = 0.8
colour = [0.5, 0.5, 0.5]
)";

TEST(ObjectCatalogue, ShippedCatalogueHasThePaperObjectsAndTenMore) {
  const ObjectCatalogue& c = ObjectCatalogue::default_catalogue();
  EXPECT_GE(c.objects().size(), 12U);
  const ObjectModel& glue = c.get("glue_stick");
  ASSERT_EQ(glue.parts.size(), 1U);
  EXPECT_EQ(glue.parts[0].shape, Shape::kCylinder);
  EXPECT_NEAR(glue.parts[0].size.x(), 0.015, 1e-12);
  EXPECT_NEAR(glue.grasp_width, 0.030, 1e-12);
  const ObjectModel& bottle = c.get("spray_bottle");
  EXPECT_NEAR(bottle.parts[0].size.x(), 0.025, 1e-12);
  for (const char* id : {"tennis_ball", "tea_box", "soda_can", "mug", "marker", "sponge"})
    EXPECT_TRUE(c.contains(id)) << id;
  for (const ObjectModel& o : c.objects()) {
    // plausible everyday objects: graspable sizes and masses, a grasp height on the object
    EXPECT_GT(o.mass, 0.005) << o.id;
    EXPECT_LT(o.mass, 1.0) << o.id;
    EXPECT_GT(o.grasp_width, 0.01) << o.id;
    EXPECT_LT(o.grasp_width, 0.12) << o.id;
    EXPECT_GT(o.grasp_height, 0.0) << o.id;
    EXPECT_LE(o.grasp_height, o.height) << o.id;
    EXPECT_GT(o.friction, 0.1) << o.id;
  }
  // a composite: the mug's handle is a second part
  EXPECT_EQ(c.get("mug").parts.size(), 2U);
}

TEST(ObjectCatalogue, UnitsAreConvertedAtTheEdge) {
  const ObjectCatalogue c = ObjectCatalogue::from_toml(kGood, "test.toml");
  const ObjectModel& o = c.get("thing");
  EXPECT_NEAR(o.mass, 0.040, 1e-12);
  EXPECT_NEAR(o.height, 0.100, 1e-12);
  EXPECT_NEAR(o.parts[0].base_T_part.translation().z(), 0.050, 1e-12);
  EXPECT_NEAR(o.grasp_height, 0.100 * 2.0 / 3.0, 1e-12);
}

TEST(ObjectCatalogue, UnknownIdListsTheIds) {
  const ObjectCatalogue& c = ObjectCatalogue::default_catalogue();
  EXPECT_THROW(c.get("teapot"), ConfigError);
  try {
    c.get("teapot");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("glue_stick"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("teapot"), std::string::npos) << e.what();
  }
}

struct BadCase {
  std::string from, to, expect;
};

TEST(ObjectCatalogue, MalformedEntriesNameTheLineAndTheField) {
  const std::vector<BadCase> cases = {
      {"shape = \"cylinder\"", "shape = \"cone\"", "test.toml:4: objects[0].shape"},
      {"diameter_mm = 30", "diameter_mm = -30", "test.toml:5: objects[0].diameter_mm"},
      {"mass_g = 40", "mass_kg = 40", "test.toml:7: objects[0].mass_kg: unknown field"},
      {"mass_g = 40", "weight = 4", "objects[0].weight: unknown field"},
      {"friction = 0.8", "friction = \"high\"", "test.toml:8: objects[0].friction"},
      {"friction = 0.8", "friction = 0", "objects[0].friction"},
      {"colour = [0.5, 0.5, 0.5]", "colour = [0.5, 2.0, 0.5]", "test.toml:9: objects[0].colour"},
      {"colour = [0.5, 0.5, 0.5]", "colour = [0.5]", "objects[0].colour"},
      {"id = \"thing\"", "id = \"Big Thing\"", "test.toml:3: objects[0].id"},
      {"height_mm = 100", "height_mm = 100\ngrasp_height_mm = 150", "grasp_height_mm"},
      {"[[objects]]", "[[objects]", "test.toml:2"},
  };
  for (const BadCase& c : cases) {
    std::string text = kGood;
    const auto pos = text.find(c.from);
    ASSERT_NE(pos, std::string::npos) << c.from;
    text.replace(pos, c.from.size(), c.to);
    const std::string err = load_error(text);
    EXPECT_NE(err.find(c.expect), std::string::npos) << "for " << c.to << ": " << err;
  }
  // missing fields
  for (const char* line : {"mass_g = 40\n", "diameter_mm = 30\n", "shape = \"cylinder\"\n"}) {
    std::string text = kGood;
    text.erase(text.find(line), std::string(line).size());
    EXPECT_FALSE(load_error(text).empty()) << line;
  }
  // the same id twice, and an empty catalogue
  EXPECT_NE(load_error(kGood + kGood).find("used twice"), std::string::npos);
  EXPECT_NE(load_error("title = 1\n").find("title"), std::string::npos);
  EXPECT_FALSE(load_error("").empty());
  // a part that floats above the table
  const std::string floating = R"(
[[objects]]
id = "floater"
mass_g = 10
friction = 0.5
colour = [1, 1, 1]
[[objects.parts]]
shape = "sphere"
diameter_mm = 20
position_mm = [0, 0, 30]
)";
  EXPECT_NE(load_error(floating).find("lowest point"), std::string::npos) << load_error(floating);
  EXPECT_THROW(ObjectCatalogue::from_file("/nonexistent/objects.toml"), ConfigError);
}

}  // namespace
}  // namespace graspctl
