#include "console/cli.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <exception>
#include <memory>
#include <ostream>
#include <string>

#include "console/version.hpp"
#include "controller/errors.hpp"
#include "controller/hand_model.hpp"

namespace graspctl {
namespace {

std::string version_line() {
  return fmt::format("graspctl {} (commit {})", version(), git_commit());
}

// "hand-model": show the hand model a trial would use
void add_hand_model_command(CLI::App& app, std::ostream& out, int& status) {
  auto* cmd = app.add_subcommand("hand-model", "Show the hand model (fingers, joints, limits, forms)");
  auto file = std::make_shared<std::string>();
  cmd->add_option("--file", *file, "A hand model file (default: the shipped five-finger hand)");
  cmd->callback([&out, &status, file] {
    const HandModel model = file->empty() ? HandModel::default_model() : HandModel::from_file(*file);
    out << fmt::format("{}: {} fingers, {} actuated joints, {} joints, {:.3f} kg, open {:.0f} mm\n",
                       model.name(), model.finger_count(), model.dof_count(), model.joint_count(),
                       model.total_mass(), model.open_distance() * 1e3);
    for (const FingerModel& f : model.fingers()) {
      out << fmt::format("  {:<7} {} links {:.0f}/{:.0f}/{:.0f} mm\n", f.name,
                         f.is_thumb ? "thumb " : "finger", f.links[0].length * 1e3,
                         f.links[1].length * 1e3, f.links[2].length * 1e3);
    }
    for (const FingerForm& form : model.forms()) {
      std::string names;
      for (int i : form.fingers) names += (names.empty() ? "" : ", ") + model.finger(i).name;
      out << fmt::format("  form {}: {}\n", form.id, names);
    }
    status = kExitOk;
  });
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"graspctl: operator console and trial manager for adaptive compliant grasping\n"
               "with a multi-finger robot hand (simulated in ODE, or real over SocketCAN).",
               "graspctl"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", version_line(), "Print the version and the git commit");
  app.footer("Run 'graspctl COMMAND --help' for the options of one command.");
  int status = kExitOk;
  add_hand_model_command(app, out, status);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp& e) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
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
  if (app.get_subcommands().empty()) {
    out << app.help();
  }
  return status;
}

}  // namespace graspctl
