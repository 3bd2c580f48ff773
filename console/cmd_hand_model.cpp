// graspctl hand-model [--file F.toml]: the fingers, joints, limits and forms of a hand model.
#include <fmt/format.h>

#include <memory>
#include <ostream>
#include <string>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"

namespace graspctl {

void add_hand_model_commands(CLI::App& app, CliContext& ctx) {
  auto* cmd =
      app.add_subcommand("hand-model", "Show the hand model (fingers, joints, limits, forms)");
  auto file = std::make_shared<std::string>();
  cmd->add_option("--file", *file, "A hand model file (default: the shipped five-finger hand)");
  cmd->callback([&ctx, file] {
    const HandModel model = file->empty() ? default_hand_model() : HandModel::from_file(*file);
    ctx.out << fmt::format(
        "{}: {} fingers, {} actuated joints, {} joints, {:.3f} kg, open {:.0f} mm between the "
        "fingertips\n",
        model.name(), model.finger_count(), model.dof_count(), model.joint_count(),
        model.total_mass(), model.open_gap() * 1e3);
    for (const FingerModel& f : model.fingers()) {
      ctx.out << fmt::format("  {:<7} {} links {:.0f}/{:.0f}/{:.0f} mm\n", f.name,
                             f.is_thumb ? "thumb " : "finger", f.links[0].length * 1e3,
                             f.links[1].length * 1e3, f.links[2].length * 1e3);
    }
    for (const FingerForm& form : model.forms()) {
      std::string names;
      for (int i : form.fingers)
        names += (names.empty() ? "" : ", ") + model.finger(i).name;
      ctx.out << fmt::format("  form {}: {}\n", form.id, names);
    }
    ctx.status = kExitOk;
  });
}

}  // namespace graspctl
