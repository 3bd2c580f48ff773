// The campaign reader's numbers, over seeded random and adversarial values: every numeric field
// (seed, repetitions, the grid or the random placements, [controller], [sweep], [disturbance])
// either takes exactly the value its literal denotes or is refused naming its line; never a
// value that differs from the file's (an integer beyond 2^53 read as garbage was stored before).
#include <gtest/gtest.h>

#include <string>

#include "controller/errors.hpp"
#include "tests/controller/property.hpp"
#include "tests/support/number_literals.hpp"
#include "trials/campaign.hpp"

namespace graspctl::test {
namespace {

const std::string kHead = R"(name = "numbers"
seed = 11
repetitions = 2
objects = ["glue_stick"]
forms = [2]
approaches = ["top"]
)";

const std::string kTail = R"(
[controller]
closing_speed = 0.02
contact_window = 8
grasp_stiffness = 250.0
[sweep]
physics.table_friction = [0.3, 0.8]
controller.cycle_period = [0.001, 0.002]
physics.step = [0.0005, 0.00025]
object.mass = [0.04]
[disturbance]
kind = "pull6"
magnitude = 2.0
duration_s = 0.5
move_threshold_mm = 2
recover_time_s = 0.5
)";

ReadResult read_campaign(const std::string& text) {
  try {
    return {true, Campaign::from_toml(text, "c.toml").plan_json()};
  } catch (const Error& e) {
    return {false, e.what()};
  }
}

TEST(CampaignNumbersProperty, EveryNumberIsItsValueOrRefusedAtItsLine) {
  const int cases = testing::property_cases(300);
  const std::string grid = "[grid]\nx_mm = [-10, 10]\ny_mm = [0, 5]\nstep_mm = 5\n";
  const std::string random = "[random]\ncount = 4\nradius_mm = 15.5\n";
  const int grid_accepted =
      check_number_property(kHead + grid + kTail, "c.toml", read_campaign, cases, 36);
  const int random_accepted =
      check_number_property(kHead + random + kTail, "c.toml", read_campaign, cases, 37);
  // the adversarial values are mostly refused, but not all: both outcomes are exercised
  EXPECT_GT(grid_accepted + random_accepted, 0);
  EXPECT_LT(grid_accepted + random_accepted, 2 * cases);
}

}  // namespace
}  // namespace graspctl::test
