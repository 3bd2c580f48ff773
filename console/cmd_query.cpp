// graspctl query [--campaign NAME] [column=value ...] [--sql "SELECT ..."] [--json | --csv]: rows
// of the view trial_results, filtered on any column, or the rows of a read-only SQL statement.
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/db_option.hpp"
#include "console/option_checks.hpp"
#include "console/stop_signals.hpp"
#include "controller/errors.hpp"
#include "storage/database.hpp"
#include "storage/export.hpp"
#include "storage/trial_store.hpp"

namespace graspctl {

void add_query_commands(CLI::App& app, CliContext& ctx) {
  auto* cmd = app.add_subcommand(
      "query", "Rows of trial_results filtered by column=value, or a read-only SQL statement");
  auto db = std::make_shared<std::string>();
  auto campaign = std::make_shared<std::string>();
  auto filters = std::make_shared<std::vector<std::string>>();
  auto sql = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto csv = std::make_shared<bool>(false);
  add_db_option(*cmd, db);
  cmd->add_option("--campaign", *campaign, "One campaign (its latest revision)")
      ->check(not_empty("a campaign name"));
  cmd->add_option("filters", *filters, "Conditions column=value on columns of trial_results");
  cmd->add_option("--sql", *sql,
                  "One SQL statement that only reads (the database is opened "
                  "read-only)");
  auto* json_flag = cmd->add_flag("--json", *json, "As JSON");
  cmd->add_flag("--csv", *csv, "As CSV")->excludes(json_flag);
  cmd->callback([&ctx, cmd, db, campaign, filters, sql, json, csv] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    std::vector<ColumnFilter> conditions;
    for (const std::string& f : *filters) {
      const auto eq = f.find('=');
      if (eq == std::string::npos || eq == 0)
        throw ConfigError(fmt::format("query: '{}' is not a filter (expected column=value)", f));
      conditions.push_back({f.substr(0, eq), f.substr(eq + 1)});
    }
    if (cmd->count("--sql") > 0 && sql->find_first_not_of(" \t\r\n;") == std::string::npos)
      throw ConfigError("query: --sql is empty (expected one SQL statement that only reads)");
    if (!sql->empty() && (!conditions.empty() || !campaign->empty()))
      throw ConfigError(
          "query: --sql takes no --campaign or column=value filters (put them in "
          "the WHERE clause)");
    Database database = Database::open(resolve_db_path(*db), Database::Mode::kReadOnly);
    QueryResult result;
    if (!sql->empty()) {
      result = run_readonly_sql(database, *sql);
    } else {
      result = TrialStore(database).query(
          campaign->empty() ? std::nullopt : std::optional<std::string>(*campaign), conditions);
    }
    if (*json)
      ctx.out << to_json(result);
    else if (*csv)
      ctx.out << to_csv(result);
    else if (!sql->empty())
      ctx.out << to_table(result);
    else {
      std::vector<std::string> shown{"campaign",    "revision",   "trial_id", "object",
                                     "form",        "approach",   "strategy", "offset_x_mm",
                                     "offset_y_mm", "repetition", "outcome",  "failure_reason",
                                     "finished_at"};
      // the swept values of a campaign with a [sweep], beside the repetition
      const auto params = std::find(result.columns.begin(), result.columns.end(), "params");
      const auto p = static_cast<std::size_t>(params - result.columns.begin());
      if (params != result.columns.end() &&
          std::any_of(result.rows.begin(), result.rows.end(), [&](const auto& row) {
            const auto* text = std::get_if<std::string>(&row[p]);
            return text != nullptr && *text != "{}";
          }))
        shown.insert(std::find(shown.begin(), shown.end(), "outcome"), "params");
      // a column some row fills, shown with its companions: an operator's verdicts (real-hand
      // trials) with who gave them, the grasp's quality, the disturbance test with its result
      const auto filled = [&](const char* column) {
        const auto at = std::find(result.columns.begin(), result.columns.end(), column);
        const auto k = static_cast<std::size_t>(at - result.columns.begin());
        return at != result.columns.end() &&
               std::any_of(result.rows.begin(), result.rows.end(), [&](const auto& row) {
                 return !std::holds_alternative<std::nullptr_t>(row[k]);
               });
      };
      // the engine beside the strategy, once a trial ran on another engine than ODE
      const auto engine = std::find(result.columns.begin(), result.columns.end(), "engine");
      const auto e = static_cast<std::size_t>(engine - result.columns.begin());
      if (engine != result.columns.end() &&
          std::any_of(result.rows.begin(), result.rows.end(), [&](const auto& row) {
            const auto* text = std::get_if<std::string>(&row[e]);
            return text != nullptr && *text != "ode";
          }))
        shown.insert(std::find(shown.begin(), shown.end(), "offset_x_mm"), "engine");
      if (filled("judged_by")) shown.insert(shown.end(), {"judged_by", "note"});
      if (filled("grasp_epsilon")) shown.emplace_back("grasp_epsilon");
      if (filled("disturbance")) shown.insert(shown.end(), {"disturbance", "disturbance_passed"});
      ctx.out << to_table(result, shown);
    }
    ctx.status = kExitOk;
  });
}

}  // namespace graspctl
