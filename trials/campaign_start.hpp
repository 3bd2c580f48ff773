#pragma once
//! The start of a campaign run, as the command line and the console both make it: the campaign
//! read and checked before the database is touched, its plan stored (or its stored revision found
//! to resume), its progress at the start, and the workers it runs on (one on a real hand).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include "storage/trial_store.hpp"
#include "trials/campaign.hpp"
#include "trials/runner.hpp"

namespace graspctl {

//! A campaign ready to run.
struct CampaignStart {
  CampaignInfo info;
  bool created = false;       //!< this start stored its plan (a new campaign or revision)
  CampaignProgress progress;  //!< at the start
  bool real_hand = false;     //!< its backend is a hand (is_real_hand): one trial at a time
};

//! The campaign file, else the preset called preset, read and checked against its backend
//! (check_campaign); throws ConfigError naming the problem. Touches no database.
Campaign checked_campaign(const std::string& file, const std::string& preset);

//! Stores the plan of a checked campaign in the database at db (created if missing), or finds it
//! stored to resume (prepare_campaign). When stop turns true while the plan is stored, nothing is
//! stored, a database file this call created is removed again, and StoppedError is thrown.
CampaignStart start_campaign(const std::filesystem::path& db, const Campaign& campaign,
                             Revision revision, const std::atomic<bool>* stop = nullptr);

//! A campaign stored in the database at db already, by name, to resume.
CampaignStart resume_campaign(const std::filesystem::path& db, const std::string& name);

//! What one more worker adds to a run's address space [bytes]: its thread's stack (8 MiB) and,
//! for the first threads, a malloc arena of its own (64 MiB reserved); measured with VmPeak at 1,
//! 8 and 32 workers (docs/reliability.md, Memory).
inline constexpr std::uint64_t kWorkerAddressSpace = 80ULL << 20U;

//! How many workers the address-space limit of this process (RLIMIT_AS, as `ulimit -v` sets it)
//! leaves room for, from what the process maps now (VmSize of /proc/self/status) and
//! kWorkerAddressSpace per worker; INT_MAX without a limit.
int workers_within_address_space();

//! The workers a run gets, and why fewer than asked when so.
struct WorkerCount {
  int workers = 1;
  std::string note;  //!< empty, or a line that says why fewer workers start than asked for
};

//! How many workers a run of the campaign gets: one on a real hand, else jobs (0: every core),
//! at most as many as the address-space limit leaves room for (the note says so). Throws
//! ConfigError when the limit leaves room for none.
WorkerCount campaign_workers(const CampaignStart& start, int jobs);

}  // namespace graspctl
