#pragma once
// Fixtures that tests and benchmarks share: campaign files of known size and the files of a
// trial database. Only text and files here, no graspctl library, so that anything may link it.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace graspctl::test {

//! A campaign file, typed. toml() writes its lines in a fixed order, so that a test may replace
//! one and know the line of the error it expects: name, label, operator, backend, objects, forms,
//! approaches, strategies, repetitions, seed, then the [grid] table (x_mm, y_mm, step_mm), then
//! `tables`. Empty texts and lists, one repetition and no seed leave their line out.
struct CampaignFile {
  std::string name = "c";
  std::string label;
  std::string operator_name;
  std::string backend;  //!< empty: the simulation
  std::vector<std::string> objects{"glue_stick"};
  std::vector<int> forms{2};
  std::vector<std::string> approaches{"top"};
  std::vector<std::string> strategies;  //!< empty: both
  int repetitions = 1;
  std::optional<std::int64_t> seed;
  std::array<double, 2> x_mm{0.0, 0.0};
  std::array<double, 2> y_mm{0.0, 0.0};
  double step_mm = 10.0;
  std::string tables;  //!< TOML after the grid: [sweep], [controller], ...

  std::string toml() const;
};

//! A campaign file of eight short simulated trials: the glue stick, form 2, from the top, offsets
//! x = 0 and 10 mm (y = 0), two repetitions, both strategies, seed 3. The lines stand in a fixed
//! order (name, label, objects, forms, approaches, repetitions, seed, then the [grid] table: x_mm,
//! y_mm, step_mm), so that a test may replace one and know the line of the error it expects.
std::string eight_trial_campaign(std::string_view name, std::string_view label);

//! A real-hand campaign file rehearsed on the emulator backend: two trials of the adaptive 2-finger
//! top grasp of the glue stick at x = 0 and 10 mm, operator "ana", seed 5, named "rehearsal".
std::string rehearsal_campaign();

//! A database file in the system's temporary directory that no other process running now names:
//! "<stem>-<process id>.db". Nothing is created.
std::filesystem::path temp_database_path(std::string_view stem);

//! Removes a SQLite database file with its write-ahead log and shared-memory files, those that
//! exist; nothing happens for a missing one.
void remove_database_files(const std::filesystem::path& db);

}  // namespace graspctl::test
