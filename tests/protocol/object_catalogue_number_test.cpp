// The object catalogue reader's numbers, over seeded random and adversarial values: every number
// of the shipped catalogue (sizes, masses, frictions, colours, placements of parts, grasp
// heights) either takes exactly the value its literal denotes or is refused naming its line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "controller/errors.hpp"
#include "protocol/object_catalogue.hpp"
#include "tests/controller/property.hpp"
#include "tests/support/number_literals.hpp"

namespace graspctl::test {
namespace {

// every value of every object, exactly (hexadecimal floats)
std::string projection(const ObjectCatalogue& catalogue) {
  std::string out;
  for (const ObjectModel& o : catalogue.objects()) {
    out += fmt::format("{} {:a} {:a} {:a} {:a} {:a} colour", o.id, o.mass, o.friction,
                       o.grasp_height, o.grasp_width, o.height);
    for (float c : o.colour)
      out += fmt::format(" {:a}", c);
    for (const ObjectPart& p : o.parts) {
      out += fmt::format(" | {} {:a} {:a} {:a}", to_string(p.shape), p.size.x(), p.size.y(),
                         p.size.z());
      const auto& m = p.base_T_part.matrix();
      for (int i = 0; i < 16; ++i)
        out += fmt::format(" {:a}", m.data()[i]);
    }
    out += "\n";
  }
  return out;
}

ReadResult read_catalogue(const std::string& text) {
  try {
    return {true, projection(ObjectCatalogue::from_toml(text, "o.toml"))};
  } catch (const Error& e) {
    return {false, e.what()};
  }
}

TEST(ObjectCatalogueNumbersProperty, EveryNumberIsItsValueOrRefusedAtItsLine) {
  std::ifstream in(std::string(GRASPCTL_DATA_DIR) + "/objects.toml");
  std::ostringstream text;
  text << in.rdbuf();
  const int cases = testing::property_cases(400);
  const int accepted = check_number_property(text.str(), "o.toml", read_catalogue, cases, 41);
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, cases);
}

}  // namespace
}  // namespace graspctl::test
