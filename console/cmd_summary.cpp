// graspctl summary [--campaign NAME] [--json | --csv]: success rates with Wilson intervals, the
// paired comparison with the exact McNemar test, covered areas and tolerated offsets.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/db_option.hpp"
#include "console/option_checks.hpp"
#include "console/stop_signals.hpp"
#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "trials/statistics.hpp"

namespace graspctl {

void add_summary_commands(CLI::App& app, CliContext& ctx) {
  auto* cmd = app.add_subcommand(
      "summary",
      "Per campaign, object, form, approach and strategy: successes, rates with 95% "
      "Wilson intervals, the paired comparison (exact McNemar), areas and tolerated "
      "offsets");
  auto db = std::make_shared<std::string>();
  auto campaign = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto csv = std::make_shared<bool>(false);
  add_db_option(*cmd, db);
  cmd->add_option("--campaign", *campaign, "One campaign (its latest revision); default: all")
      ->check(not_empty("a campaign name"));
  auto* json_flag = cmd->add_flag("--json", *json, "As JSON");
  cmd->add_flag("--csv", *csv, "As CSV")->excludes(json_flag);
  cmd->callback([&ctx, db, campaign, json, csv] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    Database database = Database::open(resolve_db_path(*db), Database::Mode::kReadOnly);
    TrialStore store(database);
    std::vector<CampaignSummary> summaries;
    if (!campaign->empty()) {
      summaries.push_back(summarize(store, store.require_campaign(*campaign)));
    } else {
      // the latest revision of every campaign
      for (const CampaignProgress& p : store.list_campaigns())
        if (store.find_campaign(p.campaign.name)->revision == p.campaign.revision)
          summaries.push_back(summarize(store, p.campaign));
    }
    if (*json)
      ctx.out << summary_json(summaries);
    else if (*csv)
      ctx.out << summary_csv(summaries);
    else
      ctx.out << (summaries.empty() ? "no campaigns stored\n" : summary_text(summaries));
    ctx.status = kExitOk;
  });
}

}  // namespace graspctl
