// Trial databases for the console's tests, written through the storage layer: campaigns with a
// known pattern of outcomes, so that a test knows what the console must show.
#pragma once

#include <filesystem>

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

//! Whether the adaptive / non-adaptive strategy succeeds in the fixture's cell (x, y) [mm].
bool fixture_adaptive_succeeds(double x_mm, double y_mm);
bool fixture_non_adaptive_succeeds(double x_mm, double y_mm);

}  // namespace graspctl::test
