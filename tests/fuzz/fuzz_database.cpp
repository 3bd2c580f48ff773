#include "tests/fuzz/fuzz_database.hpp"

#include <cstddef>
#include <system_error>
#include <vector>

#include "storage/trial_store.hpp"
#include "trials/campaign.hpp"

namespace graspctl::fuzz {
namespace {

constexpr const char* kCampaign = R"(name = "fuzz"
label = "fuzz target database"
objects = ["glue_stick"]
forms = [2]
approaches = ["top"]
seed = 7

[grid]
x_mm = [0, 10]
y_mm = [0, 0]
step_mm = 10

[sweep]
controller.grasp_stiffness = [110, 220]
)";

}  // namespace

void write_fuzz_database(const std::filesystem::path& path) {
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm"})
    std::filesystem::remove(path.string() + suffix, ignored);
  Database db = Database::open(path, Database::Mode::kCreate);
  TrialStore store(db);
  const Campaign campaign = Campaign::from_toml(kCampaign, "fuzz.toml");
  const CampaignInfo info = store.create_campaign(campaign.info(1), campaign.expand());
  const std::vector<PlannedTrial> trials = store.planned_trials(info.id, false);
  for (std::size_t i = 0; i < trials.size(); i += 2) {
    StoredResult r;
    r.outcome = i % 4 == 0 ? "success" : "failure";
    r.failure_reason = i % 4 == 0 ? "" : "slipped";
    r.wall_time_s = 0.5;
    r.contact_times_s = "[0.1,null]";
    r.grasp_forces_n = "[1.5,null]";
    store.store_result(trials[i].id, r);
  }
}

}  // namespace graspctl::fuzz
