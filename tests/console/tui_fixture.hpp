// Trial databases for the console's tests, written through the storage layer: campaigns with a
// known pattern of outcomes, so that a test knows what the console must show.
#pragma once

#include <filesystem>
#include <string>

namespace graspctl::test {

//! Offsets of the fixture's grid: -10 to +10 mm in 5 mm steps, along x and y.
inline constexpr double kFixtureHalfRangeMm = 10.0;
inline constexpr double kFixtureStepMm = 5.0;

//! Writes a database with two campaigns:
//! - "fig5-mini" (label "glue stick from the top", backend sim): glue_stick, form 2, top, both
//!   strategies, the 5 x 5 grid, one repetition: 50 trials, all finished. Adaptive succeeds
//!   everywhere except at |x| = 10 mm and |y| = 10 mm together (4 corner cells); non-adaptive
//!   succeeds only where |x| <= 5 mm and |y| <= 5 mm (9 cells).
//! - "side-mini" (label "side grasp", backend sim): glue_stick, form 2, side, adaptive only, the
//!   5 x 1 row at y = 0, 4 repetitions: 20 trials, of which the first 8 are finished (failures).
void write_fixture_db(const std::filesystem::path& path);

//! A campaign of the console's tests: the 2-finger top grasp of the glue stick.
struct GlueStickCampaign {
  std::string name;
  std::string label;
  std::string backend = "sim";
  std::string strategies = R"(["adaptive"])";  //!< a TOML array
  int seed = 7;
  int repetitions = 1;
  //! the grid [mm]
  double x_min_mm = 0;
  double x_max_mm = 0;
  double y_min_mm = 0;
  double y_max_mm = 0;
  double step_mm = 5;
};

//! The campaign file (TOML) of c.
std::string campaign_file_text(const GlueStickCampaign& c);

//! Whether the adaptive / non-adaptive strategy succeeds in the fixture's cell (x, y) [mm].
bool fixture_adaptive_succeeds(double x_mm, double y_mm);
bool fixture_non_adaptive_succeeds(double x_mm, double y_mm);

}  // namespace graspctl::test
