#pragma once
//! What a campaign will run, said before it runs: its trials and settings in a few lines, and an
//! estimate of how long it takes, from the pace of the trials stored in the database.

#include <optional>
#include <string>
#include <vector>

#include "storage/trial_store.hpp"
#include "trials/campaign.hpp"

namespace graspctl::tui {

//! How long a plan takes on its workers, and what that was estimated from.
struct RunEstimate {
  //! wall time [s]; empty when some form and engine of the plan has no stored trial to go by
  std::optional<double> seconds;
  int workers = 1;
  //! e.g. "from 1204 stored trials: 2-finger on ode 0.26 s, 5-finger on ode 0.86 s each", or why
  //! there is none ("no estimate: no stored trial of a 5-finger grasp on mujoco to go by")
  std::string basis;
};

//! The plan's trials on its workers, each taking the mean wall time of the stored trials of its
//! form and engine.
RunEstimate estimate_run(const std::vector<PlannedTrial>& trials,
                         const std::vector<TrialPace>& paces, int workers);

//! "1 h 51 min", "4 min 10 s", "40 s".
std::string format_duration(double seconds);

//! The lines of the dialog that asks before a new campaign runs: its name, its trials and
//! settings, the workers and the estimate.
std::vector<std::string> run_summary(const Campaign& campaign, const std::vector<TrialPace>& paces);

}  // namespace graspctl::tui
