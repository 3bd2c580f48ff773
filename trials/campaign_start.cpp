#include "trials/campaign_start.hpp"

#include <algorithm>
#include <thread>

#include "storage/database.hpp"
#include "trials/backend.hpp"
#include "trials/runner.hpp"

namespace graspctl {

Campaign checked_campaign(const std::string& file, const std::string& preset) {
  Campaign campaign = file.empty() ? Campaign::preset(preset) : Campaign::from_file(file);
  check_campaign(campaign);
  return campaign;
}

CampaignStart start_campaign(const std::filesystem::path& db, const Campaign& campaign,
                             bool new_revision) {
  Database wdb = Database::open(db, Database::Mode::kCreate);
  TrialStore store(wdb);
  const PreparedCampaign prepared = prepare_campaign(store, campaign, new_revision);
  CampaignStart s;
  s.info = prepared.info;
  s.created = prepared.created;
  s.progress = store.progress(s.info.id);
  s.real_hand = is_real_hand(s.info.backend);
  return s;
}

CampaignStart resume_campaign(const std::filesystem::path& db, const std::string& name) {
  Database wdb = Database::open(db, Database::Mode::kReadWrite);
  TrialStore store(wdb);
  CampaignStart s;
  s.info = store.require_campaign(name);
  s.progress = store.progress(s.info.id);
  s.real_hand = is_real_hand(s.info.backend);
  return s;
}

int campaign_workers(const CampaignStart& start, int jobs) {
  if (start.real_hand) return 1;
  return jobs > 0 ? jobs : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
}

}  // namespace graspctl
