#include "console/cli.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include <exception>
#include <new>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "console/commands.hpp"
#include "console/stop_signals.hpp"
#include "console/version.hpp"
#include "controller/errors.hpp"

namespace graspctl {
namespace {

std::string version_line() {
  return fmt::format("graspctl {} (commit {})", version(), git_commit());
}

//! The command path ("graspctl experiment") and the deepest command the parse selected.
std::pair<std::string, const CLI::App*> selected_command(const CLI::App& app) {
  std::string path = app.get_name();
  const CLI::App* at = &app;
  for (auto subs = at->get_subcommands(); !subs.empty(); subs = at->get_subcommands()) {
    at = subs.front();
    path += " " + at->get_name();
  }
  return {path, at};
}

//! For a command group given no subcommand or an unknown word: a message that names the word
//! and lists the subcommands; empty when the error is another one.
std::string explain_missing_subcommand(const CLI::App& app, const CLI::ParseError& e) {
  const auto [path, at] = selected_command(app);
  if (e.get_name() != "RequiredError" || at->get_require_subcommand_min() == 0) return {};
  std::vector<std::string> names;
  for (const CLI::App* sub : at->get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  const std::vector<std::string> extra = at->remaining();
  const std::string choices = fmt::format("expected one of: {}", fmt::join(names, ", "));
  if (extra.empty()) return fmt::format("{}: a subcommand is required; {}", path, choices);
  return fmt::format("{}: '{}' is not a subcommand; {}", path, extra.front(), choices);
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  g_stop = false;  // a signal of this command's, not of one before it in the same process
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
    const std::string missing = explain_missing_subcommand(app, e);
    if (!missing.empty()) {
      err << missing << "\n"
          << "Run '" << selected_command(app).first << " --help' for usage.\n";
      return kExitUsage;
    }
    err << "graspctl: " << e.what() << "\n"
        << "Run 'graspctl --help' for usage.\n";
    return kExitUsage;
  } catch (const Error& e) {
    err << "graspctl: " << e.what() << "\n";
    // a signal stopped it (a read that was interrupted, a plan being stored)
    if (dynamic_cast<const StoppedError*>(&e) != nullptr || g_stop.load()) return kExitInterrupted;
    return kExitUsage;
  } catch (const std::bad_alloc&) {
    // a limit on memory (ulimit -v, a container's): every result stored before is kept
    err << "graspctl: out of memory: the command stopped; everything stored before is kept "
           "(a campaign resumes where it stopped; with fewer --jobs it needs less memory)\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    err << "graspctl: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (app.get_subcommands().empty()) out << app.help();
  return ctx.status;
}

}  // namespace graspctl
