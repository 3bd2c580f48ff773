// Fuzz target: a campaign file through the path `graspctl campaign run F.toml` takes before it
// touches a database: parsing and checking the TOML, then checking it against the shipped object
// catalogue and hand model (objects, forms, reach, controller parameters, grasp plans), counting
// and expanding its trials. Bad input may only ever be a graspctl::Error; anything else
// (another exception, a sanitizer report, an expansion that disagrees with its count) is a finding.
//
// The grasp plans are left out: a campaign names a grasp by object, form and approach, all from
// the shipped catalogue and hand, so the plan of every grasp a campaign can ask for is fixed
// (the unit tests plan them), and planning one takes seconds in this build. Grasps of an object,
// form or approach the catalogue or the hand does not have are checked as in the program.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "sim/object_catalogue.hpp"
#include "trials/backend.hpp"
#include "trials/campaign.hpp"

namespace {

using namespace graspctl;

// larger plans are counted but not expanded, to keep each run short
constexpr std::size_t kExpandLimit = 2000;

using GraspKey = std::tuple<std::string, int, Approach>;
std::set<GraspKey> g_shipped;  // every grasp of a shipped object, form and approach

GraspKey key(const CampaignGrasp& g) {
  return {g.object, g.form, g.approach};
}

// check_campaign on the campaign without the grasps of the shipped catalogue and hand
void check(const Campaign& campaign) {
  Campaign probe = campaign;
  probe.grasps.clear();
  for (const CampaignGrasp& g : campaign.grasps)
    if (!g_shipped.contains(key(g))) probe.grasps.push_back(g);
  check_campaign(probe);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // loaded once per process, as in the program
  const HandModel& hand = default_hand_model();
  for (const sim::ObjectModel& object : sim::ObjectCatalogue::default_catalogue().objects())
    for (const FingerForm& form : hand.forms())
      for (const Approach approach : {Approach::kTop, Approach::kSide})
        g_shipped.insert({object.id, form.id, approach});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Campaign campaign = Campaign::from_toml(text, "fuzz.toml");
    check(campaign);
    const std::size_t count = campaign.trial_count();
    if (count <= kExpandLimit && campaign.expand().size() != count) std::abort();
    (void)campaign.plan_json();
    (void)campaign.info(1);
  } catch (const Error&) {
    // refused with a message: what bad input must get
  }
  return 0;
}
