// graspctl trial: one simulated grasp trial, its outcome and metrics (text or JSON).
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/option_checks.hpp"
#include "console/trial_pictures.hpp"
#include "controller/approach_clearance.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_types.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"
#include "sim/trial_parameters.hpp"
#include "storage/output_guard.hpp"

namespace graspctl {
namespace {

struct TrialArgs {
  std::string object = "glue_stick";
  int form = 2;
  std::string approach = "top";
  std::string strategy = "adaptive";
  std::string engine = "ode";
  std::string offset = "0,0";
  std::uint64_t seed = 1;
  std::vector<std::string> params;
  std::string trace;
  std::string snapshot;
  std::string at;
  std::string plot;
  std::string objects;
  std::string hand;
  std::string disturbance = "none";
  double disturbance_magnitude = 0.0;
  double disturbance_duration = 0.0;
  bool json = false;
};

// the disturbance test the options ask for, checked
DisturbanceParams disturbance_params(const TrialArgs& args) {
  const auto kind = parse_disturbance_kind(args.disturbance);
  if (!kind)
    throw ConfigError(
        fmt::format("--disturbance: expected none, pull6 or bump, found \"{}\"", args.disturbance));
  if (*kind == DisturbanceKind::kNone) {
    if (args.disturbance_magnitude != 0.0)
      throw ConfigError(fmt::format(
          "--disturbance-magnitude {}: given without --disturbance pull6 or bump, whose size it "
          "sets",
          args.disturbance_magnitude));
    if (args.disturbance_duration != 0.0)
      throw ConfigError(fmt::format(
          "--disturbance-duration {}: given without --disturbance pull6 or bump, whose length "
          "it sets",
          args.disturbance_duration));
  }
  DisturbanceParams d;
  d.kind = *kind;
  d.magnitude = args.disturbance_magnitude;
  d.duration = args.disturbance_duration;
  try {
    d.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("--{}", e.what()));
  }
  return d;
}

bool parse_number(std::string_view text, double& out) {
  while (!text.empty() && text.front() == ' ')
    text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ')
    text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(out);
}

// "x,y" in millimetres at the edge; metres inside
std::pair<double, double> parse_offset(const std::string& text) {
  const auto comma = text.find(',');
  double x = 0.0, y = 0.0;
  if (comma == std::string::npos || !parse_number(std::string_view(text).substr(0, comma), x) ||
      !parse_number(std::string_view(text).substr(comma + 1), y))
    throw ConfigError(fmt::format(
        "--offset: expected two numbers in millimetres, x,y (for example 20,0), found \"{}\"",
        text));
  return {x * 1e-3, y * 1e-3};
}

}  // namespace

std::vector<std::pair<std::string, double>> parse_param_overrides(
    const std::vector<std::string>& items) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    double v = 0.0;
    if (eq == std::string::npos || eq == 0 ||
        !parse_number(std::string_view(item).substr(eq + 1), v))
      throw ConfigError(
          fmt::format("--param: expected name=value with a number (for example "
                      "closing_speed=0.05), found \"{}\"",
                      item));
    std::string name = item.substr(0, eq);
    // a parameter given twice, bare or qualified, would run the last value silently
    const TrialParameter* p = find_trial_parameter(name);
    const std::string& qualified = p != nullptr ? p->name : name;
    for (const auto& [other, value] : out) {
      const TrialParameter* q = find_trial_parameter(other);
      if ((q != nullptr ? q->name : other) == qualified)
        throw ConfigError(
            fmt::format("--param {}: {} is given twice (also as {}={}); give each parameter once",
                        item, qualified, other, value));
    }
    out.emplace_back(std::move(name), v);
  }
  return out;
}

namespace {

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// the held force per pull direction, or null where the pull did not run
nlohmann::json pull_json(const TrialMetrics& m) {
  if (std::all_of(m.pull_held_force.begin(), m.pull_held_force.end(),
                  [](double f) { return std::isnan(f); }))
    return nullptr;
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t k = 0; k < kPullDirections.size(); ++k)
    out[std::string(kPullDirections[k])] = number_or_null(m.pull_held_force[k]);
  return out;
}

nlohmann::json plan_json(const GraspPlan& plan, const HandModel& hand) {
  const DescentClearance& d = plan.descent;
  nlohmann::json exposed = nullptr;
  if (d.exposed_cells > 0)
    exposed = {{"cells", d.exposed_cells},
               {"of", d.cells},
               {"x_mm", {d.exposed_min.x() * 1e3, d.exposed_max.x() * 1e3}},
               {"y_mm", {d.exposed_min.y() * 1e3, d.exposed_max.y() * 1e3}}};
  return {{"grasp_height_mm", plan.object.grasp_height * 1e3},
          {"grasp_depth_mm", plan.grasp_depth * 1e3},
          {"error_mm", {d.error.x() * 1e3, d.error.y() * 1e3}},
          {"clearance_mm", d.clearance * 1e3},
          {"clear", d.clear},
          {"least_clear_part", part_name(hand, d.finger, d.link)},
          {"exposed", exposed}};
}

nlohmann::json to_json(const TrialResult& r, const HandModel& hand, const GraspPlan& plan) {
  const TrialMetrics& m = r.metrics;
  nlohmann::json fingers = nlohmann::json::object();
  for (int f = 0; f < hand.finger_count(); ++f) {
    const auto fi = static_cast<std::size_t>(f);
    if (std::isnan(m.grasp_force[fi]) && std::isnan(m.contact_time[fi])) continue;
    fingers[hand.finger(f).name] = {{"contact_time_s", number_or_null(m.contact_time[fi])},
                                    {"grasp_force_n", number_or_null(m.grasp_force[fi])}};
  }
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : r.spec.params)
    params[name] = value;
  return {{"object", r.spec.object},
          {"form", r.spec.form},
          {"approach", to_string(r.spec.approach)},
          {"strategy", to_string(r.spec.strategy)},
          {"engine", to_string(r.spec.engine)},
          {"offset_x_mm", r.spec.offset_x * 1e3},
          {"offset_y_mm", r.spec.offset_y * 1e3},
          {"seed", r.spec.seed},
          {"params", params},
          {"plan", plan_json(plan, hand)},
          {"outcome", to_string(r.outcome)},
          {"failure_reason", r.failure_reason},
          {"metrics",
           {{"approach_strike", m.approach_strike < 0
                                    ? nlohmann::json(nullptr)
                                    : nlohmann::json(m.approach_strike == kPalmStrike
                                                         ? std::string("palm")
                                                         : hand.finger(m.approach_strike).name)},
            {"approach_displacement_mm", m.approach_displacement * 1e3},
            {"approach_tilt_deg", m.approach_tilt * 180.0 / M_PI},
            {"first_contact_finger", m.first_contact_finger >= 0
                                         ? nlohmann::json(hand.finger(m.first_contact_finger).name)
                                         : nlohmann::json(nullptr)},
            {"first_contact_time_s", number_or_null(m.first_contact_time)},
            {"fingers", fingers},
            {"lift_height_mm", m.lift_height * 1e3},
            {"hold_slip_mm", m.hold_slip * 1e3},
            {"grasp_tilt_deg", number_or_null(m.grasp_tilt * 180.0 / M_PI)},
            {"final_tilt_deg", m.final_tilt * 180.0 / M_PI},
            {"lift_rotation_deg", m.lift_rotation * 180.0 / M_PI},
            {"simulated_time_s", m.simulated_time},
            {"solver_messages", m.solver_messages},
            {"grasp_epsilon", number_or_null(m.grasp_epsilon)},
            {"grasp_volume", number_or_null(m.grasp_volume)},
            {"grasp_contacts",
             m.grasp_contacts >= 0 ? nlohmann::json(m.grasp_contacts) : nlohmann::json(nullptr)},
            {"pull_held_force_n", pull_json(m)},
            {"bump_recovered", m.bump_recovered >= 0 ? nlohmann::json(m.bump_recovered == 1)
                                                     : nlohmann::json(nullptr)},
            {"ended_when_decided", m.ended_when_decided}}}};
}

void add_trial_options(CLI::App& cmd, TrialArgs& args) {
  cmd.add_option("--object", args.object, "Object catalogue id (default glue_stick)");
  cmd.add_option("--form", args.form, "Finger form: 2, 3 or 5 (default 2)");
  cmd.add_option("--approach", args.approach, "top or side (default top)");
  cmd.add_option("--strategy", args.strategy, "adaptive or non-adaptive (default adaptive)");
  cmd.add_option("--engine", args.engine,
                 "Physics engine: ode or mujoco (default ode; docs/simulation.md)");
  cmd.add_option("--offset", args.offset,
                 "Object's offset from its expected position, x,y in mm (default 0,0; "
                 "write --offset=-20,0 for negative values)");
  cmd.add_option("--seed", args.seed, "Seed of jitter, friction spread and sensor noise")
      ->check(seed_value());
  cmd.add_option(
         "--param", args.params,
         "Parameter override name=value (SI units): a controller parameter, or any qualified name "
         "of graspctl parameters (physics.table_friction=0.3)")
      ->allow_extra_args(false);
  cmd.add_option("--trace", args.trace, "Write every cycle to this CSV file");
  cmd.add_option("--snapshot", args.snapshot,
                 "Write a shaded 3D picture of hand, object and table (PNG)");
  cmd.add_option("--at", args.at,
                 "When the snapshot is taken: SECONDS from the start, or a phase (settle, "
                 "approach, close, squeeze, lift, hold); default: the end");
  cmd.add_option("--plot", args.plot,
                 "Write the Fig. 3/4-style trace plot: distances, spring and damping forces (PNG)");
  cmd.add_option("--objects", args.objects, "Object catalogue file (default: the shipped one)");
  cmd.add_option("--hand", args.hand, "Hand model file (default: the shipped hand)");
  cmd.add_option("--disturbance", args.disturbance,
                 "After a successful hold: pull6 (pull the object along +-x, +-y, +-z in turn) or "
                 "bump (a short push on its side); default none");
  cmd.add_option(
      "--disturbance-magnitude", args.disturbance_magnitude,
      "pull6: the ramp's end force; bump: the push; in object weights (default 10 and 3)");
  cmd.add_option("--disturbance-duration", args.disturbance_duration,
                 "pull6: the ramp per direction; bump: the push [s] (default 1 and 0.02)");
  cmd.add_flag("--json", args.json, "Print the result as JSON");
}

// the trial the options ask for, every option checked (bad input throws ConfigError)
TrialSpec trial_spec(const TrialArgs& args, const HandModel& hand) {
  const auto [ox, oy] = parse_offset(args.offset);
  const auto approach = parse_approach(args.approach);
  if (!approach)
    throw ConfigError(fmt::format("--approach: expected top or side, found \"{}\"", args.approach));
  const auto strategy = parse_strategy(args.strategy);
  if (!strategy)
    throw ConfigError(
        fmt::format("--strategy: expected adaptive or non-adaptive, found \"{}\"", args.strategy));
  if (args.form != 2 && args.form != 3 && args.form != 5)
    throw ConfigError(fmt::format("--form: expected 2, 3 or 5, found {}", args.form));
  const auto engine = parse_engine(args.engine);
  if (!engine)
    throw ConfigError(fmt::format("--engine: expected ode or mujoco, found \"{}\"", args.engine));
  try {
    sim::require_engine(*engine);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("--engine: {}", e.what()));
  }
  if (const double reach = max_offset(hand); !(std::abs(ox) <= reach && std::abs(oy) <= reach))
    throw ConfigError(fmt::format(
        "--offset {}: ({:.1f}, {:.1f}) mm is outside the hand's reach (at most {:.0f} mm along "
        "each axis)",
        args.offset, ox * 1e3, oy * 1e3, reach * 1e3));
  if (!args.at.empty() && args.snapshot.empty())
    throw ConfigError("--at: only meaningful with --snapshot FILE.png");
  TrialSpec spec;
  spec.object = args.object;
  spec.form = args.form;
  spec.approach = *approach;
  spec.strategy = *strategy;
  spec.engine = *engine;
  spec.offset_x = ox;
  spec.offset_y = oy;
  spec.seed = args.seed;
  spec.params = parse_param_overrides(args.params);
  return spec;
}

// the result as text: the outcome, the approach, each finger's contact and force, the lift, the
// files written
// why a disturbance test asked for has no result: it runs after a successful hold only
const char* no_disturbance_result(const TrialResult& r) {
  return r.outcome == Outcome::kSuccess ? "no result (a stop or a fault cut the test short)"
                                        : "not run (it follows a successful hold only)";
}

// where the plan grasps the object and how its approach clears the object widened by the error
// the grasp is planned to absorb (the approach-clearance rule, docs/controller.md)
void print_plan(std::ostream& out, const GraspPlan& plan, const HandModel& hand) {
  const DescentClearance& d = plan.descent;
  out << fmt::format(
      "  plan: grasped {:.1f} mm above the table ({:.1f} mm high), {:.1f} mm below the palm; the "
      "approach clears the object widened by +-{:.1f} mm along x and +-{:.1f} mm across {}\n",
      plan.object.grasp_height * 1e3, plan.object.height * 1e3, plan.grasp_depth * 1e3,
      d.error.x() * 1e3, d.error.y() * 1e3,
      d.clear ? fmt::format("by {:.1f} mm", d.clearance * 1e3)
              : fmt::format("only to {:.1f} mm ({})", d.clearance * 1e3,
                            part_name(hand, d.finger, d.link)));
  if (d.exposed_cells > 0)
    out << fmt::format(
        "  exposed: an object placed at x {:+.1f} to {:+.1f} mm, y {:+.1f} to {:+.1f} mm is "
        "struck on the way by a part but the pads ({} of {} offsets {:.1f} mm apart)\n",
        d.exposed_min.x() * 1e3, d.exposed_max.x() * 1e3, d.exposed_min.y() * 1e3,
        d.exposed_max.y() * 1e3, d.exposed_cells, d.cells, kExposureStep * 1e3);
}

std::string strike_text(const TrialMetrics& m, const HandModel& hand) {
  if (m.approach_strike < 0) return "only the fingertip pads touched it";
  if (m.approach_strike == kPalmStrike) return "the palm struck it";
  return fmt::format("the {}'s proximal or medial link struck it",
                     hand.finger(m.approach_strike).name);
}

void print_trial(std::ostream& out, const TrialSpec& spec, const TrialResult& r,
                 const HandModel& hand, const GraspPlan& plan, const TrialArgs& args) {
  const TrialMetrics& m = r.metrics;
  out << fmt::format(
      "{} {}-finger {} {} grasp at offset ({:.1f}, {:.1f}) mm, seed {}{}: {}{}\n", spec.object,
      spec.form, to_string(spec.approach), to_string(spec.strategy), spec.offset_x * 1e3,
      spec.offset_y * 1e3, spec.seed,
      spec.engine == Engine::kOde ? "" : fmt::format(", on {}", to_string(spec.engine)),
      to_string(r.outcome), r.failure_reason.empty() ? "" : " (" + r.failure_reason + ")");
  print_plan(out, plan, hand);
  out << fmt::format("  approach: {}; object moved {:.1f} mm, tilted up to {:.1f} deg\n",
                     strike_text(m, hand), m.approach_displacement * 1e3,
                     m.approach_tilt * 180.0 / M_PI);
  if (m.first_contact_finger >= 0)
    out << fmt::format("  first contact: {}, {}\n", hand.finger(m.first_contact_finger).name,
                       contact_time_text(m.first_contact_time, 3));
  for (int f = 0; f < hand.finger_count(); ++f) {
    const auto fi = static_cast<std::size_t>(f);
    if (std::isnan(m.grasp_force[fi])) continue;
    out << fmt::format("  {:<7} contact {} grasp force {:.2f} N\n", hand.finger(f).name,
                       std::isnan(m.contact_time[fi]) ? std::string("never  ")
                                                      : fmt::format("{:.3f} s", m.contact_time[fi]),
                       m.grasp_force[fi]);
  }
  out << fmt::format(
      "  lift {:.1f} mm, slip during the hold {:.1f} mm, tilt {:.1f} deg when grasped and "
      "{:.1f} deg at the end, {:.2f} s simulated\n",
      m.lift_height * 1e3, m.hold_slip * 1e3, m.grasp_tilt * 180.0 / M_PI,
      m.final_tilt * 180.0 / M_PI, m.simulated_time);
  if (m.grasp_contacts >= 0)
    out << fmt::format("  grasp quality from {} contact points: epsilon {:.4f}, volume {:.3g}{}\n",
                       m.grasp_contacts, m.grasp_epsilon, m.grasp_volume,
                       m.grasp_epsilon > 0.0 ? "" : " (not force closure)");
  if (!std::isnan(m.pull_held_force[0])) {
    out << "  pulled: held";
    for (std::size_t k = 0; k < kPullDirections.size(); ++k)
      out << fmt::format(" {} {:.2f} N", kPullDirections[k], m.pull_held_force[k]);
    out << "\n";
  } else if (spec.disturbance.kind == DisturbanceKind::kPull6) {
    out << "  pulled: " << no_disturbance_result(r) << "\n";
  }
  if (m.bump_recovered >= 0)
    out << (m.bump_recovered == 1 ? "  bumped: the grasp recovered\n"
                                  : "  bumped: the grasp did not recover\n");
  else if (spec.disturbance.kind == DisturbanceKind::kBump)
    out << "  bumped: " << no_disturbance_result(r) << "\n";
  if (!args.trace.empty()) out << "  trace: " << args.trace << "\n";
  if (!args.snapshot.empty()) out << "  snapshot: " << args.snapshot << "\n";
  if (!args.plot.empty()) out << "  plot: " << args.plot << "\n";
}

void run_trial_command(CliContext& ctx, const TrialArgs& args) {
  check_command_files(
      {{CommandFile::Kind::kInput, "the hand model (--hand)", args.hand},
       {CommandFile::Kind::kInput, "the object catalogue (--objects)", args.objects},
       {CommandFile::Kind::kOutput, "--trace", args.trace, OutputFormat::kCsv},
       {CommandFile::Kind::kOutput, "--snapshot", args.snapshot, OutputFormat::kPng},
       {CommandFile::Kind::kOutput, "--plot", args.plot, OutputFormat::kPng}});
  const HandModel hand_file =
      args.hand.empty() ? default_hand_model() : HandModel::from_file(args.hand);
  TrialSpec spec = trial_spec(args, hand_file);
  spec.disturbance = disturbance_params(args);
  std::unique_ptr<ObjectCatalogue> catalogue;
  if (!args.objects.empty())
    catalogue = std::make_unique<ObjectCatalogue>(ObjectCatalogue::from_file(args.objects));
  TrialOptions options;
  options.hand = &hand_file;
  options.objects = catalogue.get();
  options.trace_csv = args.trace;
  std::unique_ptr<TrialPictures> pictures;
  if (!args.snapshot.empty() || !args.plot.empty()) {
    pictures = std::make_unique<TrialPictures>(spec, args.snapshot, args.at, args.plot);
    options.observer = [p = pictures.get()](const TrialCycle& c) { p->observe(c); };
  }
  const TrialResult r = run_trial(spec, options);
  if (pictures) pictures->write();
  const GraspPlan plan =
      plan_trial(spec, hand_file,
                 catalogue != nullptr ? *catalogue : ObjectCatalogue::default_catalogue(),
                 &apply_controller_overrides)
          .plan;
  if (args.json)
    ctx.out << to_json(r, hand_file, plan).dump(2) << "\n";
  else
    print_trial(ctx.out, spec, r, hand_file, plan, args);
  ctx.status = r.outcome == Outcome::kError ? kExitFailure : kExitOk;
}

}  // namespace

void add_trial_commands(CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<TrialArgs>();
  auto* cmd = app.add_subcommand("trial", "Run one simulated grasp trial and show its outcome");
  add_trial_options(*cmd, *args);
  cmd->callback([&ctx, args] { run_trial_command(ctx, *args); });
}

}  // namespace graspctl
