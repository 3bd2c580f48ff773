#pragma once
//! A campaign: a labelled plan of grasp trials, written in a TOML file (docs/campaigns.md) or
//! shipped as a preset (data/presets/NAME.toml). Loading checks every key and value and names the
//! file, line and column of any error; expand() turns the plan into its trials, each with its own
//! seed, in a fixed order. A [sweep] table makes every combination of the swept parameters'
//! values a setting of its own (sim/trial_parameters.hpp names the parameters).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "controller/grasp_types.hpp"
#include "protocol/disturbance.hpp"
#include "protocol/trial_types.hpp"
#include "storage/trial_store.hpp"

namespace graspctl {

//! A grid of object offsets, in the campaign file's millimetres.
struct GridPlacement {
  double x_min_mm = 0.0;
  double x_max_mm = 0.0;
  double y_min_mm = 0.0;
  double y_max_mm = 0.0;
  double step_mm = 5.0;  //!< spacing of the grid and edge length of a cell [mm]
  //! The offsets along one axis, from min to max in steps [mm].
  static std::vector<double> axis(double min_mm, double max_mm, double step_mm);
};

//! Random object offsets, uniform within a disk around the expected position, or within an
//! ellipse whose semi-axes are radius_mm along the closing direction (x) and across_mm across it.
struct RandomPlacement {
  int count = 20;           //!< placements per setting
  double radius_mm = 30.0;  //!< [mm]
  double across_mm = 0.0;   //!< 0: a disk; else the ellipse's semi-axis across (y) [mm]
};

//! One object, form and approach of a campaign.
struct CampaignGrasp {
  std::string object;
  int form = 2;
  Approach approach = Approach::kTop;
};

//! Largest offset magnitude a campaign may ask for along an axis [mm].
inline constexpr double kMaxOffsetMm = 100.0;
//! Most trials one campaign may plan.
inline constexpr std::size_t kMaxTrials = 2'000'000;

//! A parsed, checked campaign.
struct Campaign {
  std::string name;
  std::string label;
  std::string description;
  std::string operator_name;
  std::string backend = "sim";  //!< "sim", "emulator" or "can:IFACE"
  std::vector<CampaignGrasp> grasps;
  std::vector<Strategy> strategies{Strategy::kAdaptive, Strategy::kNonAdaptive};
  //! the simulation's physics engines, sorted; every trial runs on each (the trials that differ
  //! only in the engine share their seed); ODE alone unless the file says
  std::vector<Engine> engines{Engine::kOde};
  std::variant<GridPlacement, RandomPlacement> placement;
  int repetitions = 1;
  std::uint64_t seed = 1;  //!< base seed, 0 .. 2^63-1
  //! controller parameter overrides by name, in SI units, sorted by name
  std::vector<std::pair<std::string, double>> controller;
  //! swept parameters by qualified name ("physics.table_friction"), sorted by name, each with
  //! its values (SI units) in the file's order
  std::vector<std::pair<std::string, std::vector<double>>> sweep;
  //! the disturbance test after the hold of every successful trial ([disturbance]); kind none
  //! when the file has no such table
  DisturbanceParams disturbance;

  //! Loads a campaign file; throws ConfigError naming the file, line and column.
  static Campaign from_file(const std::filesystem::path& path);
  //! Parses campaign text; source names it in error messages.
  static Campaign from_toml(std::string_view text, std::string_view source);
  //! A shipped preset by name; throws ConfigError listing the presets for an unknown name.
  static Campaign preset(std::string_view name);
  //! The names of the shipped presets, sorted.
  static std::vector<std::string> preset_names();

  bool is_grid() const noexcept { return std::holds_alternative<GridPlacement>(placement); }
  //! The plan as canonical JSON: equal plans give equal text.
  std::string plan_json() const;
  //! The campaign's row (without id), for storage.
  CampaignInfo info(int revision) const;
  //! Number of combinations of the swept values: 1 when nothing is swept (SIZE_MAX when too many
  //! to count).
  std::size_t sweep_combinations_count() const;
  //! Every combination of the swept values, in order: the names sorted, the first name's values
  //! changing slowest, each name's values in the file's order; one empty combination when nothing
  //! is swept.
  std::vector<std::vector<std::pair<std::string, double>>> sweep_combinations() const;
  //! Every trial of the plan, in order: per grasp, combination of swept values, repetition,
  //! offset, engine, then strategy (so the two trials of a pair are neighbours). Paired trials
  //! share their seed, and so do the trials that differ only in the swept values.
  std::vector<PlannedTrial> expand() const;
  //! Number of trials expand() gives, without expanding (at most SIZE_MAX: a product too large
  //! to count is SIZE_MAX).
  std::size_t trial_count() const;
};

//! The seed of one trial from the base seed and what identifies its grasp, offset and repetition
//! (not the strategy, nor the swept values, so that both strategies and every swept value meet
//! the same placement jitter, friction and noise).
std::uint64_t trial_seed(std::uint64_t base, const CampaignGrasp& grasp, std::int64_t cell,
                         int repetition) noexcept;

}  // namespace graspctl
