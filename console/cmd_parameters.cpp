// graspctl parameters [--json]: every named parameter of a trial (sim/trial_parameters.hpp) with
// its default, range, unit, whether a hand can honour it, and the reason for its range: what a
// campaign's [controller] and [sweep] tables and `graspctl trial --param` take.
#include <fmt/format.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "sim/trial_parameters.hpp"

namespace graspctl {
namespace {

std::string default_text(const TrialParameter& p) {
  return p.default_value ? fmt::format("{}", *p.default_value) : "catalogue";
}

nlohmann::json parameter_json(const TrialParameter& p) {
  return {{"name", p.name},
          {"group", to_string(p.group)},
          {"default", p.default_value ? nlohmann::json(*p.default_value) : nlohmann::json(nullptr)},
          {"default_text", default_text(p)},
          {"unit", p.unit},
          {"min", p.range.min},
          {"max", p.range.max},
          {"min_open", p.range.min_open},
          {"max_open", p.range.max_open},
          {"range", p.range.text()},
          {"whole", p.whole},
          {"on_hand", p.on_hand()},
          {"meaning", p.meaning},
          {"source", p.source}};
}

}  // namespace

void add_parameter_commands(CLI::App& app, CliContext& ctx) {
  auto* cmd = app.add_subcommand(
      "parameters",
      "Every parameter a trial takes by name ([controller] and [sweep] of a campaign, trial "
      "--param): default, range, unit (SI), whether a hand honours it, and why the range");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "As JSON");
  cmd->callback([&ctx, json] {
    const auto& all = trial_parameters();
    if (*json) {
      nlohmann::json out = nlohmann::json::array();
      for (const TrialParameter& p : all)
        out.push_back(parameter_json(p));
      ctx.out << out.dump(2) << "\n";
      ctx.status = kExitOk;
      return;
    }
    ctx.out << fmt::format("{:<34} {:>10} {:<16} {:<9} {:<4}  {}\n", "name", "default", "range",
                           "unit", "hand", "source of the range");
    for (const TrialParameter& p : all)
      ctx.out << fmt::format("{:<34} {:>10} {:<16} {:<9} {:<4}  {}\n", p.name, default_text(p),
                             p.range.text(), p.unit, p.on_hand() ? "yes" : "no", p.source);
    ctx.out << "Units are SI. A name without a group (closing_speed) is a controller parameter. "
               "A hand (backend can:IFACE or emulator) honours the controller's only; object.* "
               "defaults to the catalogue's value of the trial's object.\n";
    ctx.status = kExitOk;
  });
}

}  // namespace graspctl
