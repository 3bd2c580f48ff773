#pragma once
//! The campaign runner: stores a campaign's plan, then runs its unfinished trials on N worker
//! threads through an injected trial function, storing each finished trial in its own
//! transaction. It can be stopped at any moment (a stop flag: the trials in progress finish and
//! are stored, no new one starts) or killed (only the trials in progress are lost); running it
//! again resumes. A trial is never stored twice (the database refuses a second result).
//!
//! Runs of one campaign share its trials: each takes a trial by a claim in the database
//! (storage/runner_claims.hpp) and runs only trials nobody else has claimed; when none is free but
//! some are still running elsewhere, it waits for them and takes over those of a runner that is
//! gone (killed), so that every run ends with the campaign done (or stopped). A campaign on a real
//! hand has one run at a time: a second is refused.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "protocol/trial_types.hpp"
#include "storage/runner_claims.hpp"
#include "storage/trial_store.hpp"
#include "trials/campaign.hpp"

namespace graspctl {

//! Runs one trial and returns its result. Called from several worker threads at once, so it must
//! be thread-safe. A graspctl::Error it throws stops the campaign (bad input that every further
//! trial would meet too); the trial is then not stored. A result that is an error with reason
//! "stopped" (the trial's stop flag, or the operator's stop on a real hand) is not stored either,
//! and no new trial starts after it: the trial stays unfinished and runs on the next run.
using TrialFunction = std::function<TrialResult(const TrialSpec&)>;

//! How far a run has come. Counts are of the whole campaign unless said otherwise.
struct RunProgress {
  int planned = 0;           //!< trials in the plan
  int done = 0;              //!< trials stored, by this run or an earlier one
  int done_this_run = 0;     //!< trials this run has stored
  int pending_at_start = 0;  //!< trials this run set out to do
  int in_progress = 0;       //!< trials running now
  int successes = 0;         //!< successes among the trials this run stored
  double elapsed = 0.0;      //!< wall time since the run started [s]
  double rate = 0.0;         //!< trials stored per second in this run [1/s]
  double remaining = 0.0;    //!< estimated time left at that rate [s] (NaN before the first trial)
  TrialRecord last;          //!< the trial stored last, with its result
};

//! How a run goes.
struct RunOptions {
  //! worker threads; 0: one per core (one for a real-hand backend, which refuses more)
  int jobs = 0;
  //! set it from any thread (or a signal handler) to stop after the trials in progress
  const std::atomic<bool>* stop = nullptr;
  //! called after every stored trial, from the worker thread that stored it, one call at a time
  std::function<void(const RunProgress&)> on_progress;
  //! called with a line (no newline) when the run meets another run of the campaign: one that
  //! runs some of its trials, one whose trials it waits for, one found gone whose trials it takes
  //! over; from any of the run's threads, one call at a time
  std::function<void(const std::string&)> on_notice;
};

//! What a run did.
struct RunSummary {
  int planned = 0;
  int ran = 0;        //!< trials run and stored by this run
  int workers = 0;    //!< the workers this run started (at most its unfinished trials)
  int remaining = 0;  //!< trials without a result when it ended (whoever ran the others)
  bool stopped = false;
  double elapsed = 0.0;  //!< [s]
  //! the other runs of the campaign still running when it ended, with the trials they run
  std::vector<RunnerRecord> others;
};

//! What happened when a campaign's plan met the database.
struct PreparedCampaign {
  CampaignInfo info;
  bool created = false;  //!< a new campaign or a new revision was stored
};

//! What a start does with a campaign stored already under the same name.
enum class Revision : std::uint8_t {
  kResume,        //!< resume it: the same plan resumes, another plan is refused
  kNewIfChanged,  //!< store the plan as the next revision, refused when it is the stored one's
  kNew,           //!< store the plan as the next revision even when it is the same (a rerun)
};

//! Stores the campaign's plan, or finds it stored already, as revision says. A refusal is a
//! ConfigError that says what to do instead.
PreparedCampaign prepare_campaign(TrialStore& store, const Campaign& campaign, Revision revision,
                                  const std::atomic<bool>* stop = nullptr);

//! The controller parameter overrides of a stored campaign (from its plan), by name, SI units.
std::vector<std::pair<std::string, double>> controller_overrides(const CampaignInfo& campaign);
//! The disturbance test of a stored campaign (from its plan; kind none when it has none); throws
//! StorageError for a plan whose disturbance is not what Campaign::plan_json writes.
DisturbanceParams campaign_disturbance(const CampaignInfo& campaign);
//! The trial inputs of a planned trial (millimetres to metres), with the campaign's controller
//! overrides and then the trial's swept values (PlannedTrial::params), and the campaign's
//! disturbance test; throws StorageError for swept values that are not a JSON object of numbers.
TrialSpec to_trial_spec(const PlannedTrial& trial,
                        const std::vector<std::pair<std::string, double>>& params,
                        const DisturbanceParams& disturbance = {});
//! A trial's result in the database's units (metres to millimetres, radians to degrees).
StoredResult to_stored_result(const TrialResult& result, double wall_time_s);

//! Runs every unfinished trial of a stored campaign through run_trial on options.jobs workers (one
//! for a real-hand backend, see trials/backend.hpp; more is refused with ConfigError),
//! writing through its own connection to the database file at db_path. Everything it needs
//! (the trials, the controller overrides) comes from the database, so a campaign can be resumed
//! without its file. Throws StorageError if the database cannot be opened or written, or if the
//! campaign is on a real hand and another run of it is alive, and rethrows the first exception
//! of a trial function after the other workers have stopped.
RunSummary run_campaign(const std::filesystem::path& db_path, std::int64_t campaign_id,
                        const TrialFunction& run_trial, const RunOptions& options);

}  // namespace graspctl
