#pragma once
//! Who runs which campaign now, and which of its trials each runner has taken: one row of
//! runners per process that runs a campaign (its host, that host's boot, its process id and
//! start time, a heartbeat), one row of claims per trial it has taken and not yet stored. A trial
//! with a claim is run by nobody else, so two runs of one campaign share its trials instead of
//! running each twice. A runner that was killed leaves its rows behind; the next runner proves
//! them stale from evidence (stale_reason) and deletes them, and their claims with them
//! (docs/database.md, "Runners and claims").

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "storage/database.hpp"
#include "storage/trial_store.hpp"

namespace graspctl {

//! What tells one process apart from every other, on its host and later.
struct ProcessIdentity {
  std::string host;     //!< the host name (gethostname)
  std::string boot_id;  //!< /proc/sys/kernel/random/boot_id: a new one at every boot
  std::int64_t pid = 0;
  //! when the process started, in clock ticks after the boot (/proc/PID/stat, field 22): a
  //! later process that gets the same id has another
  std::int64_t start_ticks = 0;
};

//! This process's identity.
ProcessIdentity this_process();
//! The start time of process pid on this host (/proc/PID/stat, field 22); nullopt when there is
//! no such process.
std::optional<std::int64_t> process_start_ticks(std::int64_t pid);

//! A runner of a campaign as the database records it.
struct RunnerRecord {
  std::int64_t id = 0;
  std::int64_t campaign_id = 0;
  ProcessIdentity process;
  std::string started_at;        //!< ISO 8601, UTC
  double heartbeat_age_s = 0.0;  //!< how long ago it renewed its heartbeat, by this host's clock
  int claims = 0;                //!< trials it runs now
};

//! "graspctl pid 1234 on host lab-3 since 2026-12-13T05:40:00.123Z".
std::string describe(const RunnerRecord& runner);

//! A runner on another host whose heartbeat is older than this is taken for gone [s].
inline constexpr double kRunnerStaleAfterS = 60.0;
//! How often a runner renews its heartbeat [s].
inline constexpr double kRunnerHeartbeatS = 5.0;

//! Why a runner is gone, as the evidence says, or empty while it may be alive: on this host and
//! boot, its process is gone or is another process (another start time); on this host after a
//! reboot, always; on another host, when its heartbeat is older than stale_after_s.
std::string stale_reason(const RunnerRecord& runner, const ProcessIdentity& self,
                         double stale_after_s = kRunnerStaleAfterS);

//! The runners of a campaign that the evidence does not prove gone (stale_reason empty), as
//! seen from self; reads only (a runner proves the others stale and deletes them itself).
std::vector<RunnerRecord> live_runners(const Database& db, std::int64_t campaign_id,
                                       const ProcessIdentity& self = this_process());

//! A runner that was found gone, with its claims, and why.
struct TakenOver {
  RunnerRecord runner;
  std::string reason;
};

//! One process's registration as a runner of one campaign: made by the constructor (which first
//! deletes every stale runner), deleted with its claims by the destructor. The calls share the
//! caller's connection: the caller serialises them.
class RunnerClaims {
 public:
  //! Registers. With exclusive (a campaign on one real hand), another live runner of the
  //! campaign makes it throw StorageError naming that runner, registering nothing.
  RunnerClaims(Database& db, std::int64_t campaign_id, bool exclusive = false,
               ProcessIdentity self = this_process(), double stale_after_s = kRunnerStaleAfterS);
  RunnerClaims(const RunnerClaims&) = delete;
  RunnerClaims& operator=(const RunnerClaims&) = delete;
  ~RunnerClaims();

  std::int64_t id() const noexcept { return id_; }
  //! The campaign's other runners (all of them alive when last looked at).
  std::vector<RunnerRecord> others() const;
  //! The runners found gone since the last call (on registration and by claim_next).
  std::vector<TakenOver> take_taken_over();
  //! Takes the next trial that has neither a result nor a claim, most fingers first (they cost
  //! the most per step, so the last trials of a run are short ones), then in plan order; when
  //! there is none, deletes the stale runners and looks again. nullopt: none is free.
  std::optional<PlannedTrial> claim_next();
  //! Stores the result of a trial this runner claimed and drops the claim, in one transaction;
  //! false (nothing stored) when the trial had a result already.
  bool store(std::int64_t trial_id, const StoredResult& result);
  //! Drops the claim of a trial that was not stored, so that another runner may take it.
  void release(std::int64_t trial_id);
  //! Renews the heartbeat.
  void heartbeat();
  //! The campaign's planned trials and those without a result.
  std::pair<int, int> planned_and_unfinished() const;
  //! The campaign's trials that other runners have claimed.
  int claimed_by_others() const;

 private:
  void delete_stale();
  Database& db_;
  std::int64_t campaign_id_;
  ProcessIdentity self_;
  double stale_after_s_;
  std::int64_t id_ = 0;
  std::vector<TakenOver> taken_over_;
};

}  // namespace graspctl
