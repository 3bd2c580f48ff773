// graspctl experiment springs|collision: the paper's Fig. 3 and Fig. 4 on the simulated hand.
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "controller/output_file.hpp"
#include "sim/experiments.hpp"

namespace graspctl {

namespace {

struct ExperimentArgs {
  std::string out;
  std::vector<std::string> params;
  bool json = false;
};

void report(CliContext& ctx, const sim::ExperimentSummary& s, const std::string& out, bool json) {
  if (json) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, value] : s.figures)
      j[name] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
    j["trace"] = out;
    ctx.out << j.dump(2) << "\n";
  } else {
    ctx.out << s.text << "  trace: " << out << "\n";
  }
  ctx.status = s.figure("blow_up") != 0.0 ? kExitFailure : kExitOk;
}

}  // namespace

void add_experiment_commands(CLI::App& app, CliContext& ctx) {
  auto* cmd =
      app.add_subcommand("experiment", "The paper's controller experiments (Fig. 3, Fig. 4)");
  cmd->require_subcommand(1);
  auto springs_args = std::make_shared<ExperimentArgs>();
  springs_args->out = "fig3_springs.csv";
  auto* springs = cmd->add_subcommand(
      "springs",
      "Fig. 3: three fingers; the thumb is pushed, the others follow to the rest length");
  springs->add_option("--out", springs_args->out, "Trace CSV to write (default fig3_springs.csv)");
  springs->add_option("--param", springs_args->params, "Controller parameter override name=value");
  springs->add_flag("--json", springs_args->json, "Print the summary as JSON");
  springs->callback([&ctx, springs_args] {
    require_output_path("--out", springs_args->out, OutputFormat::kCsv);
    const auto s =
        sim::run_springs_experiment(springs_args->out, parse_param_overrides(springs_args->params));
    report(ctx, s, springs_args->out, springs_args->json);
  });
  auto collision_args = std::make_shared<ExperimentArgs>();
  collision_args->out = "fig4_collision.csv";
  auto* collision = cmd->add_subcommand(
      "collision", "Fig. 4: two adjacent fingers pushed together; the collision spring repels");
  collision->add_option("--out", collision_args->out,
                        "Trace CSV to write (default fig4_collision.csv)");
  collision->add_option("--param", collision_args->params,
                        "Controller parameter override name=value");
  collision->add_flag("--json", collision_args->json, "Print the summary as JSON");
  collision->callback([&ctx, collision_args] {
    require_output_path("--out", collision_args->out, OutputFormat::kCsv);
    const auto s = sim::run_collision_experiment(collision_args->out,
                                                 parse_param_overrides(collision_args->params));
    report(ctx, s, collision_args->out, collision_args->json);
  });
}

}  // namespace graspctl
