#pragma once
//! The cross-check of the two physics engines: a campaign with engines = ["ode", "mujoco"] runs
//! every trial on both with the same seed, and the pairs of trials that differ only in the engine
//! (TrialStore::engine_pairs) say how far the engines agree on the outcome. Per setting and
//! strategy, pooled per setting and over the whole campaign: the 2x2 table of the outcomes, the
//! agreement rate, Cohen's kappa and the exact McNemar test of whether the engines' success rates
//! differ; and the pairs on which they disagree, for a look at both trials.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "storage/trial_store.hpp"

namespace graspctl {

//! The 2x2 table of paired outcomes on the two engines.
struct EngineCounts {
  int both = 0;         //!< a: both engines' trials succeeded
  int ode_only = 0;     //!< b: only the ODE trial succeeded
  int mujoco_only = 0;  //!< c: only the MuJoCo trial succeeded
  int neither = 0;      //!< d: both failed
  int pairs() const noexcept { return both + ode_only + mujoco_only + neither; }
  int agreeing() const noexcept { return both + neither; }
  void add(bool ode_success, bool mujoco_success) noexcept;
};

//! The share of pairs on which the engines agree, (a + d) / n; NaN without pairs.
double agreement_rate(const EngineCounts& c) noexcept;
//! Cohen's kappa, (po - pe) / (1 - pe), with po the agreement rate and pe the agreement expected
//! by chance from the marginals, pe = p_ode p_mujoco + (1 - p_ode)(1 - p_mujoco). NaN where it is
//! undefined: without pairs, and when pe = 1 (both engines constant, on the same outcome).
//! Computed on the integer counts, so that kappa is exactly 1 when b = c = 0 (and pe < 1).
double cohen_kappa(const EngineCounts& c) noexcept;
//! The exact two-sided McNemar p of b against c (mcnemar_exact_p): whether the engines' success
//! rates differ.
double engine_mcnemar_p(const EngineCounts& c);
//! Why kappa is undefined, for text ("no pairs", "both engines always succeed", "both engines
//! always fail"); empty where it is defined.
std::string kappa_undefined_reason(const EngineCounts& c);

//! The cross-check of one setting: pooled over its strategies, and per strategy.
struct SettingAgreement {
  GraspSetting setting;  //!< with engine "ode", as the pairs name it
  EngineCounts pooled;
  //! per strategy ("adaptive", "non_adaptive"), in the order the pairs first name them
  std::vector<std::pair<std::string, EngineCounts>> strategies;
};

//! The cross-check of a whole campaign.
struct EngineAgreement {
  EngineCounts overall;
  std::vector<SettingAgreement> settings;  //!< in plan order
  //! the pairs on which the engines disagree (b and c), in plan order
  std::vector<EnginePair> disagreements;
  //! pairs left out because either trial ended in an error
  int error_pairs = 0;
};

//! Tallies the pairs (in plan order, as TrialStore::engine_pairs gives them).
EngineAgreement engine_agreement(const std::vector<EnginePair>& pairs, int error_pairs);

//! One offset of the engines' map of a setting and strategy (graspctl export engines): its pairs
//! and in how many of them each engine's trial succeeded.
struct EngineCell {
  double offset_x_mm = 0.0;
  double offset_y_mm = 0.0;
  int pairs = 0;
  int ode_successes = 0;
  int mujoco_successes = 0;
};

//! The pairs of one setting (engine "ode", as the pairs name it) and strategy, per offset, in the
//! order the pairs first reach each offset; the table of those pairs in counts if given.
std::vector<EngineCell> engine_cells(const std::vector<EnginePair>& pairs,
                                     const GraspSetting& setting, const std::string& strategy,
                                     EngineCounts* counts = nullptr);

//! "agree 112 (93.3%), kappa 0.84, only ode 5, only mujoco 3, exact McNemar p = 0.7266"; kappa
//! as "kappa undefined (both engines always succeed)" where it is undefined.
std::string engine_counts_text(const EngineCounts& c);
//! The summary's lines of the cross-check, each starting with two spaces: the overall line, one
//! per setting, one per strategy of a setting with more than one, the pairs left out for an
//! error, and the first `listed` disagreeing pairs (then how many more).
std::string engine_agreement_text(const EngineAgreement& a, int listed);
//! The same as JSON, with every disagreeing pair.
nlohmann::json engine_agreement_json(const EngineAgreement& a);

}  // namespace graspctl
