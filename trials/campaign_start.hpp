#pragma once
//! The start of a campaign run, as the command line and the console both make it: the campaign
//! read and checked before the database is touched, its plan stored (or its stored revision found
//! to resume), its progress at the start, and the workers it runs on (one on a real hand).

#include <filesystem>
#include <string>

#include "storage/trial_store.hpp"
#include "trials/campaign.hpp"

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
//! stored to resume (prepare_campaign).
CampaignStart start_campaign(const std::filesystem::path& db, const Campaign& campaign,
                             bool new_revision);

//! A campaign stored in the database at db already, by name, to resume.
CampaignStart resume_campaign(const std::filesystem::path& db, const std::string& name);

//! How many workers a run of the campaign gets: one on a real hand, else jobs (0: every core).
int campaign_workers(const CampaignStart& start, int jobs);

}  // namespace graspctl
