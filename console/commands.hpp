#pragma once
//! The subcommands of graspctl. Each group of commands lives in its own console/cmd_*.cpp and
//! registers itself on the CLI11 app through one add_*_commands function, listed in cli.cpp.
//! A command's callback does the work, writes to ctx.out, and sets ctx.status; errors a user can
//! fix are thrown as graspctl::Error (exit status 2), anything else is an internal error (1).

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace graspctl {

//! What every command needs from the command line around it.
struct CliContext {
  std::ostream& out;  //!< normal output (results, tables, JSON)
  std::ostream& err;  //!< diagnostics and progress
  int status = 0;     //!< exit status the command sets
};

//! graspctl hand-model: shows the hand model a trial would use.
void add_hand_model_commands(CLI::App& app, CliContext& ctx);
//! graspctl hand status|enable|disable|estop and graspctl hand-emulator (cmd_hand.cpp).
void add_hand_commands(CLI::App& app, CliContext& ctx);

//! graspctl campaign run|list|show, summary, query, export csv|json: campaigns, the trial
//! database and its summaries (cmd_campaign.cpp, cmd_summary.cpp, cmd_query.cpp, cmd_export.cpp).
void add_campaign_commands(CLI::App& app, CliContext& ctx);
void add_summary_commands(CLI::App& app, CliContext& ctx);
void add_query_commands(CLI::App& app, CliContext& ctx);
void add_export_commands(CLI::App& app, CliContext& ctx);

//! graspctl trial and graspctl experiment: one simulated grasp trial; the Fig. 3 and 4 experiments.
void add_trial_commands(CLI::App& app, CliContext& ctx);
void add_experiment_commands(CLI::App& app, CliContext& ctx);
//! Parses the --param name=value overrides of trial and experiment (SI units); throws ConfigError
//! naming a malformed one (cmd_trial.cpp).
std::vector<std::pair<std::string, double>> parse_param_overrides(
    const std::vector<std::string>& items);

//! graspctl parameters: every named parameter of a trial with its range (cmd_parameters.cpp).
void add_parameter_commands(CLI::App& app, CliContext& ctx);

//! graspctl console: the full-screen ncurses operator console.
void add_console_commands(CLI::App& app, CliContext& ctx);

//! graspctl export map|panel: success-region maps as PNG. Given the export command, adds to it;
//! given the top app, attaches to an export command registered before it, else creates one.
void add_export_image_commands(CLI::App& app, CliContext& ctx);

}  // namespace graspctl
