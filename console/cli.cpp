#include "console/cli.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <exception>
#include <ostream>
#include <string>

#include "console/commands.hpp"
#include "console/version.hpp"
#include "controller/errors.hpp"

namespace graspctl {
namespace {

std::string version_line() {
  return fmt::format("graspctl {} (commit {})", version(), git_commit());
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "graspctl: operator console and trial manager for adaptive compliant grasping\n"
      "with a multi-finger robot hand (simulated in ODE, or real over SocketCAN).",
      "graspctl"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", version_line(), "Print the version and the git commit");
  app.footer("Run 'graspctl COMMAND --help' for the options of one command.");
  CliContext ctx{out, err};

  // every command group, one line each
  add_hand_model_commands(app, ctx);
  add_hand_commands(app, ctx);
  add_campaign_commands(app, ctx);
  add_summary_commands(app, ctx);
  add_query_commands(app, ctx);
  add_export_commands(app, ctx);
  add_trial_commands(app, ctx);
  add_experiment_commands(app, ctx);
  add_parameter_commands(app, ctx);
  add_console_commands(app, ctx);
  add_export_image_commands(app, ctx);  // after any other export group: it attaches to theirs

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    out << version_line() << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    err << "graspctl: " << e.what() << "\n"
        << "Run 'graspctl --help' for usage.\n";
    return kExitUsage;
  } catch (const Error& e) {
    err << "graspctl: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "graspctl: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (app.get_subcommands().empty()) out << app.help();
  return ctx.status;
}

}  // namespace graspctl
