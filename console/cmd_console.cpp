// graspctl console [--db PATH] [--log PATH] [--operator NAME]: the full-screen operator console.
#include <fmt/format.h>
#include <unistd.h>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/db_option.hpp"
#include "console/tui/app.hpp"
#include "console/tui/campaign_run.hpp"
#include "console/tui/log.hpp"
#include "console/tui/storage_source.hpp"
#include "console/tui/terminal.hpp"
#include "controller/errors.hpp"
#include "storage/output_guard.hpp"
#include "storage/text_limits.hpp"

namespace graspctl {
namespace {

// why the database cannot be written, or "": the file (when it exists) and its folder (where
// SQLite keeps its journal) must both be writable
std::string write_problem(const std::filesystem::path& db, const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(db, ec) && access(db.c_str(), W_OK) != 0) {
    return fmt::format("{} is not writable: {}", db.string(), std::strerror(errno));
  }
  if (access(dir.c_str(), W_OK) != 0) {
    return fmt::format("its folder {} is not writable: {}", dir.string(), std::strerror(errno));
  }
  return {};
}

struct ConsoleOptions {
  std::shared_ptr<std::string> db = std::make_shared<std::string>();
  std::string log;
  std::string operator_name;
  int poll_ms = 500;
};

}  // namespace

void add_console_commands(CLI::App& app, CliContext& ctx) {
  auto* cmd = app.add_subcommand(
      "console", "The full-screen operator console: campaigns, live trials, maps, queries");
  auto opts = std::make_shared<ConsoleOptions>();
  add_db_option(*cmd, opts->db);
  cmd->add_option("--log", opts->log,
                  "The console's log file (default: graspctl-console.log beside the database)");
  cmd->add_option("--operator", opts->operator_name,
                  "Who judges real-hand trials (default: asked once, $USER offered)");
  cmd->add_option("--poll-ms", opts->poll_ms, "How often the database is re-read [ms]")
      ->check(CLI::Range(50, 60000));
  cmd->callback([&ctx, opts] {
    if (const std::string problem = text_problem(kOperatorLimit, opts->operator_name);
        !problem.empty())
      throw ConfigError(fmt::format("--operator: {}", problem));
    const std::filesystem::path db = resolve_db_path(*opts->db);
    const std::filesystem::path dir = db.parent_path().empty() ? "." : db.parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) {
      throw ConfigError(
          fmt::format("--db {}: the folder {} does not exist", db.string(), dir.string()));
    }
    const std::string read_only = write_problem(db, dir);
    // the log beside the database, or in the temporary folder when that folder is read-only
    std::filesystem::path log_path = opts->log;
    if (log_path.empty()) {
      log_path = (read_only.empty() || access(dir.c_str(), W_OK) == 0
                      ? dir
                      : std::filesystem::temp_directory_path()) /
                 "graspctl-console.log";
    }
    check_command_files({{CommandFile::Kind::kDatabase, "the database", db},
                         {CommandFile::Kind::kOutput, "--log", log_path, OutputFormat::kLog}});
    // before the log file is made: a console that cannot start leaves no file behind
    if (isatty(STDIN_FILENO) != 1 || isatty(STDOUT_FILENO) != 1)
      throw ConfigError(
          "graspctl console needs a terminal: standard input and output must be a tty (use "
          "'graspctl campaign' and 'graspctl query' in scripts)");
    tui::Log log(log_path);
    const tui::CloseReportsToLog close_reports(log);
    tui::AppConfig config;
    config.db_label = db.string();
    config.db_path = db;
    config.data = [db] { return std::make_unique<tui::StorageSource>(db); };
    config.run = tui::make_campaign_runner(db);
    config.poll = std::chrono::milliseconds(opts->poll_ms);
    config.operator_name = opts->operator_name;
    config.read_only = read_only;
    if (opts->log.empty() && log_path.parent_path() != dir) {
      config.log_elsewhere = fmt::format("{} (the database's folder {} is not writable)",
                                         log_path.string(), dir.string());
    }
    config.export_dir = dir;
    int signal = 0;
    std::string report;
    {
      // the terminal outlives the app: its workers end (and the log says so) before curses does
      tui::Terminal terminal;
      tui::App console(std::move(config), log);
      console.run(terminal);
      signal = console.ended_by_signal();
      if (signal != 0) report = console.signal_report();
    }
    // once curses has given the screen back: a signal's end is said, and reported as shells do
    if (signal != 0) {
      fmt::print(stderr, "{}\n", report);
      log.write(report);
    }
    ctx.status = signal != 0 ? 128 + signal : kExitOk;
  });
}

}  // namespace graspctl
