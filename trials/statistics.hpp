#pragma once
//! The statistics of the summaries: success rates with their 95% Wilson score intervals, the exact
//! McNemar test on paired trials, the success area each strategy covers on a grid, and the
//! largest offsets it tolerates along each axis; and the summary of a whole campaign built from
//! them, per setting (object, form, approach, the swept parameters' values and the engine) and,
//! for a campaign with a [sweep], per combination of swept values over all its grasps; and, for a
//! campaign that runs both physics engines, their cross-check (trials/engine_agreement.hpp).

#include <optional>
#include <string>
#include <vector>

#include "storage/trial_store.hpp"
#include "trials/engine_agreement.hpp"
#include "trials/quality_summary.hpp"

namespace graspctl {

//! z of a two-sided 95% interval.
inline constexpr double kZ95 = 1.959963984540054;

//! A closed interval of rates in [0, 1].
struct Interval {
  double lower = 0.0;
  double upper = 0.0;
};

//! The Wilson score interval of k successes in n attempts (n > 0):
//! (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n) with p = k/n.
//! For n = 0 it is [0, 1]. Throws ConfigError if k > n or either is negative.
Interval wilson_interval(int successes, int attempts, double z = kZ95);

//! The two-sided exact McNemar p-value of b and c discordant pairs: the binomial test of
//! min(b, c) in b + c trials at 1/2, p = min(1, 2 sum_{i <= min(b,c)} C(b+c, i) / 2^(b+c));
//! 1 when b + c = 0.
double mcnemar_exact_p(int b, int c);

//! The counts of a paired comparison.
struct PairedCounts {
  int both = 0;               //!< pairs where both strategies succeeded
  int adaptive_only = 0;      //!< b: only the adaptive one succeeded
  int non_adaptive_only = 0;  //!< c: only the non-adaptive one succeeded
  int neither = 0;
  int pairs() const noexcept { return both + adaptive_only + non_adaptive_only + neither; }
  double p_value() const { return mcnemar_exact_p(adaptive_only, non_adaptive_only); }
};

//! Covered areas of one setting: grid cells with a success rate of at least 50%, each step^2.
struct AreaComparison {
  double adaptive_mm2 = 0.0;
  double non_adaptive_mm2 = 0.0;
  //! adaptive / non-adaptive; nullopt when the non-adaptive area is zero
  std::optional<double> ratio() const noexcept;
  //! (ratio - 1) * 100, the paper's "increase in area coverage" [%]
  std::optional<double> increase_percent() const noexcept;
};

//! The largest offsets a strategy tolerates from the expected position, along +x, -x, +y and -y
//! [mm]: walking out from the centre along the axis (the row or column of cells nearest to it),
//! the farthest cell reached through cells that all have a success rate of at least 50%.
//! nullopt if even the cell nearest the centre fails (or has no attempts).
struct ToleratedOffsets {
  std::optional<double> plus_x, minus_x, plus_y, minus_y;
};

//! Success rate of a tally: successes / attempts (NaN without attempts).
double success_rate(const StrategyTally& t) noexcept;
//! Covered area of a strategy over cells [mm^2].
double covered_area_mm2(const std::vector<MapCell>& cells, bool adaptive);
//! Tolerated offsets of a strategy over the cells of one setting.
ToleratedOffsets tolerated_offsets(const std::vector<MapCell>& cells, bool adaptive);

//! One line of a summary: a setting and strategy with its tallies.
struct SummaryRow {
  GraspSetting setting;
  StrategyTally tally;
  Interval ci;  //!< 95% Wilson interval of the rate
};

//! What a summary says of one setting beyond its rows.
struct SettingSummary {
  GraspSetting setting;
  PairedCounts paired;
  std::optional<AreaComparison> area;  //!< grid campaigns with both strategies
  std::optional<ToleratedOffsets> adaptive_tolerated, non_adaptive_tolerated;  //!< grids only
  //! the grasps' quality and the disturbance test (docs/quality.md); nullopt where nothing was
  //! measured (a real hand without a manual bump or pull)
  std::optional<SettingQuality> quality;
};

//! What a summary says of one combination of swept values, over every grasp of the campaign.
struct ValueSummary {
  std::string params;  //!< the swept values as canonical JSON (GraspSetting::params)
  //! the engine of these trials when the campaign ran on several (GraspSetting::engine); empty
  //! when it ran on one
  std::string engine;
  StrategyTally adaptive{"adaptive"}, non_adaptive{"non_adaptive"};
  Interval adaptive_ci, non_adaptive_ci;
  PairedCounts paired;  //!< the pairs of this combination's trials
};

//! The summary of one campaign revision.
struct CampaignSummary {
  CampaignProgress progress;
  std::vector<SummaryRow> rows;
  std::vector<SettingSummary> settings;
  //! over all settings; on a campaign of several engines over the first engine's settings only
  //! (engine names it), so that no seed is counted twice
  StrategyTally adaptive{"adaptive"}, non_adaptive{"non_adaptive"};
  Interval adaptive_ci, non_adaptive_ci;
  PairedCounts paired;  //!< over the same settings
  //! the engine the overall tallies count when the campaign ran on several; empty on one
  std::string engine;
  //! per combination of swept values (and engine, on a campaign of several), in plan order;
  //! empty when the campaign sweeps nothing and ran on one engine
  std::vector<ValueSummary> values;
  //! who judged the trials of a real-hand campaign, with how many each (empty: the physics)
  std::vector<std::pair<std::string, int>> judges;
  //! the cross-check of the engines; nullopt unless the campaign has pairs of trials that differ
  //! only in the engine (finished, or left out for an error)
  std::optional<EngineAgreement> engines;
};

//! How many of the engines' disagreeing pairs summary_text lists (the JSON lists them all).
inline constexpr int kListedDisagreements = 20;

CampaignSummary summarize(const TrialStore& store, const CampaignInfo& campaign);

//! "adaptive 231/240 (96.3%, 95% CI 93.0-98.0%) versus non-adaptive 188/240 (78.3%, 95% CI
//! ...), exact McNemar p = ..." for a summary with both strategies.
std::string paired_sentence(const CampaignSummary& s);
//! What a value summary is of: its swept values ("controller.closing_speed=0.05"), on a campaign
//! of several engines with its engine ("... on mujoco", or "on mujoco" alone).
std::string value_label(const ValueSummary& v);
//! The same sentence for one combination of swept values.
std::string paired_sentence(const ValueSummary& v);
//! A setting for people: "glue_stick, 2 fingers, top", then its swept values if any
//! (", controller.closing_speed=0.05"), then " on mujoco" if its engine is not ODE (a real
//! hand's, with none, says nothing either).
std::string setting_text(const GraspSetting& g);
//! A rate as "93.3%"; "-" for NaN.
std::string percent_text(double rate);
//! A p-value as "0.7266", or "1.23e-05" below 1e-4.
std::string p_value_text(double p);
//! The whole summary as plain text for a terminal.
std::string summary_text(const std::vector<CampaignSummary>& summaries);
//! As JSON (one object per campaign).
std::string summary_json(const std::vector<CampaignSummary>& summaries);
//! As CSV: one row per campaign, setting and strategy.
std::string summary_csv(const std::vector<CampaignSummary>& summaries);

}  // namespace graspctl
