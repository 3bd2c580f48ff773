#pragma once
//! Runs campaigns for the console: the campaign runner of trials/ on the database file, with the
//! backend's trial function, reporting progress after every stored trial and a live view of one
//! trial at a time (the first worker free to show it), throttled to what a screen can show.

#include <Eigen/Core>
#include <filesystem>

#include "console/tui/data.hpp"
#include "controller/hand_model.hpp"
#include "sim/trial.hpp"

namespace graspctl::tui {

//! The run function of the console's run worker for the database at db. A new campaign from a
//! preset or a file is checked and stored first (the database is created if missing); an
//! existing one resumes. Trials run on every core; a stop lets the trials in progress finish. A
//! campaign on a hand (is_real_hand) runs one trial at a time, guided by the run context's guide
//! and stopped by its emergency stop; its live view comes from the guide's cycles.
CampaignRunFn make_campaign_runner(const std::filesystem::path& db);

//! One cycle of a trial as the live pane shows it. object_start is where the object stood at the
//! start [m] (its displacement is measured from there; only a simulated cycle has a scene); wall
//! is the wall-clock time since the trial started [s].
LiveView live_view(const TrialSpec& spec, const TrialCycle& cycle, const HandModel& hand,
                   const Eigen::Vector3d& object_start, double wall);

}  // namespace graspctl::tui
