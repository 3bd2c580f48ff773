// graspctl export csv|json --campaign NAME [--param NAME=VALUE ...] --out FILE: a campaign's
// trial_results rows (those of one combination of swept values, with --param), written to a
// temporary file and renamed, so that FILE is never half-written. Other export formats (the
// images) attach further subcommands to the same export command.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/db_option.hpp"
#include "console/option_checks.hpp"
#include "console/param_filters.hpp"
#include "console/stop_signals.hpp"
#include "controller/output_file.hpp"
#include "storage/database.hpp"
#include "storage/export.hpp"
#include "storage/output_guard.hpp"
#include "storage/trial_store.hpp"

namespace graspctl {
namespace {

void add_table_export(CLI::App& export_cmd, CliContext& ctx, const std::string& format) {
  auto* cmd = export_cmd.add_subcommand(format, fmt::format("A campaign's trial_results rows as {}",
                                                            format == "csv" ? "CSV" : "JSON"));
  auto db = std::make_shared<std::string>();
  auto campaign = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto params = std::make_shared<std::vector<std::string>>();
  add_db_option(*cmd, db);
  cmd->add_option("--campaign", *campaign, "The campaign (its latest revision)")
      ->required()
      ->check(not_empty("a campaign name"));
  cmd->add_option("--param", *params,
                  "Only the trials of this swept value, NAME=VALUE (SI units); repeat for a "
                  "sweep of several parameters")
      ->allow_extra_args(false);
  cmd->add_option("--out", *out, "The file to write")->required();
  cmd->callback([&ctx, db, campaign, out, params, format] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    const OutputFormat output_format = format == "csv" ? OutputFormat::kCsv : OutputFormat::kJson;
    const std::filesystem::path db_path = resolve_db_path(*db);
    check_command_files({{CommandFile::Kind::kDatabase, "the database", db_path},
                         {CommandFile::Kind::kOutput, "--out", *out, output_format}});
    Database database = Database::open(db_path, Database::Mode::kReadOnly);
    const TrialStore store(database);
    const auto filters = swept_value_filters(*params, store, store.require_campaign(*campaign));
    const QueryResult rows = store.query(*campaign, {}, filters);
    write_output_file(*out, format == "csv" ? to_csv(rows) : to_json(rows), output_format);
    ctx.err << fmt::format("wrote {} rows of campaign {} to {}\n", rows.rows.size(), *campaign,
                           *out);
    ctx.status = kExitOk;
  });
}

}  // namespace

void add_export_commands(CLI::App& app, CliContext& ctx) {
  auto* cmd = app.add_subcommand("export", "Export a campaign's trials (csv, json) or images");
  cmd->require_subcommand(1);
  add_table_export(*cmd, ctx, "csv");
  add_table_export(*cmd, ctx, "json");
}

}  // namespace graspctl
