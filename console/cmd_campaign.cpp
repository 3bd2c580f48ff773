// graspctl campaign run|list|show: stores a campaign's plan and runs its unfinished trials on N
// workers (resumable, Ctrl-C stops after the trials in progress), or on a real hand one at a
// time with the operator at the terminal; lists and shows campaigns.
#include <fmt/format.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "console/cli.hpp"
#include "console/commands.hpp"
#include "console/db_option.hpp"
#include "console/option_checks.hpp"
#include "console/progress_reporter.hpp"
#include "console/stop_signals.hpp"
#include "console/terminal_guide.hpp"
#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "sim/trial.hpp"
#include "storage/database.hpp"
#include "storage/text_limits.hpp"
#include "storage/trial_store.hpp"
#include "trials/backend.hpp"
#include "trials/campaign.hpp"
#include "trials/campaign_start.hpp"
#include "trials/hand_trial.hpp"
#include "trials/runner.hpp"
#include "trials/statistics.hpp"

namespace graspctl {
namespace {

// who judges the trials: --operator, else the campaign's operator, else $USER
std::string operator_for(const std::string& option, const Campaign& campaign) {
  if (!option.empty()) return option;  // checked by run_command
  if (!campaign.operator_name.empty()) return campaign.operator_name;
  if (const char* user = std::getenv("USER");
      user != nullptr && *user != '\0' && text_problem(kOperatorLimit, user).empty())
    return user;
  return "operator";
}

std::string tally_short(const StrategyTally& t) {
  return fmt::format("{}/{}", t.successes, t.attempts());
}

void run_command(CliContext& ctx, const std::string& file, const std::string& preset,
                 const std::string& db_option, int jobs, bool new_revision,
                 const std::string& operator_option) {
  if (file.empty() == preset.empty())
    throw ConfigError("campaign run: give either a campaign file or --preset NAME (presets: " + [] {
      std::string l;
      for (const auto& n : Campaign::preset_names())
        l += (l.empty() ? "" : ", ") + n;
      return l;
    }() + ")");
  if (jobs < 0) throw ConfigError(fmt::format("--jobs {}: expected 0 (all cores) or more", jobs));
  if (const std::string problem = text_problem(kOperatorLimit, operator_option); !problem.empty())
    throw ConfigError(fmt::format("--operator: {}", problem));
  // everything is checked before the database is touched, so bad input changes no file
  const Campaign campaign = checked_campaign(file, preset);
  const bool real_hand = is_real_hand(campaign.backend);
  std::unique_ptr<TerminalGuide> guide;
  RealHandSetup setup;
  if (real_hand) {
    if (jobs > 1)
      throw ConfigError(fmt::format(
          "--jobs {}: backend '{}' is one hand, which runs one trial at a time (leave --jobs "
          "out or give 1)",
          jobs, campaign.backend));
    if (isatty(STDIN_FILENO) != 1)
      throw ConfigError(fmt::format(
          "campaign '{}' runs on a real hand (backend '{}'): an operator places each object and "
          "judges each trial, so it needs a terminal on stdin; run it from a terminal, or from "
          "the console (graspctl console)",
          campaign.name, campaign.backend));
    guide =
        std::make_unique<TerminalGuide>(ctx.err, operator_for(operator_option, campaign), g_stop);
    setup.guide = guide.get();
    setup.trial.emergency_stop = &g_emergency_stop;
  }
  TrialFunction trial = trial_function(campaign.backend, setup);
  // the simulated trials see the second Ctrl-C (g_abort) and end at their next cycle
  if (campaign.backend == "sim")
    trial = [](const TrialSpec& spec) {
      TrialOptions options;
      options.stop = &g_abort;
      return run_trial(spec, options);
    };
  const std::filesystem::path db_path = resolve_db_path(db_option);

  // from here a signal stops the command cleanly: while the plan is stored nothing of it is kept
  // (a database file this command made is removed again), later the trials in progress end
  const StopSignals signals;
  CampaignStart start;
  try {
    start = start_campaign(db_path, campaign,
                           new_revision ? Revision::kNewIfChanged : Revision::kResume, &g_stop);
  } catch (const StoppedError& e) {
    ctx.err << "graspctl: " << e.what() << "\n";
    ctx.status = kExitInterrupted;
    return;
  }
  if (start.created)
    ctx.err << fmt::format("campaign {} revision {}: stored the plan of {} trials in {}\n",
                           campaign.name, start.info.revision, start.progress.planned,
                           db_path.string());
  else
    ctx.err << fmt::format("campaign {} revision {}: {} of {} trials done, resuming\n",
                           campaign.name, start.info.revision, start.progress.done,
                           start.progress.planned);

  const WorkerCount count = campaign_workers(start, jobs);
  if (!count.note.empty()) ctx.err << count.note << "\n";
  const int workers = count.workers;
  const bool terminal = &ctx.err == &std::cerr && isatty(STDERR_FILENO) == 1;
  ProgressReporter reporter(ctx.err, terminal);
  RunSummary summary;
  {
    RunOptions options;
    options.jobs = workers;
    options.stop = &g_stop;
    if (guide != nullptr) {
      // between the prompts: one plain line per stored trial
      options.on_progress = [&](const RunProgress& p) {
        const StoredResult& r = *p.last.result;
        guide->say(fmt::format("  stored: {}{} judged by {}; {}/{} trials done\n", r.outcome,
                               r.failure_reason.empty() ? "" : " (" + r.failure_reason + ")",
                               r.judged_by.empty() ? "-" : r.judged_by, p.done, p.planned));
      };
      options.on_notice = [&](const std::string& line) { guide->say(line + "\n"); };
    } else {
      options.on_progress = [&](const RunProgress& p) { reporter.update(p); };
      options.on_notice = [&](const std::string& line) { reporter.note(line); };
    }
    try {
      summary = run_campaign(db_path, start.info.id, trial, options);
    } catch (...) {
      reporter.finish();
      throw;
    }
    reporter.finish();
  }
  const bool interrupted = g_stop.load();
  ctx.err << fmt::format("ran {} trials on {} worker{} in {:.1f} s ({:.2f} trials/s)\n",
                         summary.ran, summary.workers, summary.workers == 1 ? "" : "s",
                         summary.elapsed,
                         summary.elapsed > 0 ? summary.ran / summary.elapsed : 0.0);
  if (summary.remaining > 0) {
    // an operator's stop at the guide's prompt is a normal end; Ctrl-C is an interruption
    const bool by_operator = guide != nullptr && guide->operator_stopped() && !interrupted;
    std::string running_elsewhere;
    for (const RunnerRecord& r : summary.others)
      if (r.claims > 0)
        running_elsewhere += fmt::format("; {} runs {} of them", describe(r), r.claims);
    ctx.err << fmt::format(
        "stopped{}: {} of {} trials remain{}; run the same command again to resume\n",
        by_operator ? " by the operator" : "", summary.remaining, summary.planned,
        running_elsewhere);
    ctx.status = by_operator ? kExitOk : kExitInterrupted;
    return;
  }
  Database db = Database::open(db_path, Database::Mode::kReadOnly);
  TrialStore store(db);
  const CampaignProgress p = store.progress(start.info.id);
  ctx.out << fmt::format("campaign {} revision {}: all {} trials done", p.campaign.name,
                         p.campaign.revision, p.planned);
  for (const StrategyTally& t : p.strategies)
    ctx.out << fmt::format(", {} {}", t.strategy, tally_short(t));
  ctx.out << "\n";
  ctx.status = kExitOk;
}

nlohmann::json progress_json(const CampaignProgress& p) {
  nlohmann::json j = {{"campaign", p.campaign.name},
                      {"revision", p.campaign.revision},
                      {"label", p.campaign.label},
                      {"backend", p.campaign.backend},
                      {"operator", p.campaign.operator_name},
                      {"created_at", p.campaign.created_at},
                      {"planned", p.planned},
                      {"done", p.done}};
  for (const StrategyTally& t : p.strategies)
    j["strategies"][t.strategy] = {{"planned", t.planned},
                                   {"successes", t.successes},
                                   {"failures", t.failures},
                                   {"errors", t.errors}};
  return j;
}

void list_command(CliContext& ctx, const std::string& db_option, bool json) {
  Database db = Database::open(resolve_db_path(db_option), Database::Mode::kReadOnly);
  TrialStore store(db);
  const auto campaigns = store.list_campaigns();
  if (json) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& p : campaigns)
      all.push_back(progress_json(p));
    ctx.out << all.dump(2) << "\n";
    return;
  }
  if (campaigns.empty()) {
    ctx.out << "no campaigns stored\n";
    return;
  }
  ctx.out << fmt::format("{:<20} {:>3} {:<10} {:>13} {:>10} {:>12}  {}\n", "campaign", "rev",
                         "backend", "done", "adaptive", "non-adaptive", "label");
  for (const auto& p : campaigns) {
    std::string adaptive = "-";
    std::string non_adaptive = "-";
    for (const StrategyTally& t : p.strategies)
      (t.strategy == "adaptive" ? adaptive : non_adaptive) = tally_short(t);
    ctx.out << fmt::format("{:<20} {:>3} {:<10} {:>13} {:>10} {:>12}  {}\n", p.campaign.name,
                           p.campaign.revision, p.campaign.backend,
                           fmt::format("{}/{}", p.done, p.planned), adaptive, non_adaptive,
                           p.campaign.label);
  }
}

void show_command(CliContext& ctx, const std::string& db_option, const std::string& name,
                  std::optional<int> revision, bool json) {
  Database db = Database::open(resolve_db_path(db_option), Database::Mode::kReadOnly);
  TrialStore store(db);
  const CampaignInfo c = store.require_campaign(name, revision);
  const CampaignSummary s = summarize(store, c);
  if (json) {
    nlohmann::json j = progress_json(s.progress);
    j["plan"] = nlohmann::json::parse(c.plan);
    j["summary"] = nlohmann::json::parse(summary_json({s}))[0];
    ctx.out << j.dump(2) << "\n";
    return;
  }
  const nlohmann::json plan = nlohmann::json::parse(c.plan);
  ctx.out << fmt::format("campaign {} revision {} ({})\n", c.name, c.revision, c.created_at);
  if (!c.label.empty()) ctx.out << fmt::format("  label:       {}\n", c.label);
  if (!c.description.empty()) ctx.out << fmt::format("  description: {}\n", c.description);
  if (!c.operator_name.empty()) ctx.out << fmt::format("  operator:    {}\n", c.operator_name);
  ctx.out << fmt::format("  backend:     {}\n", c.backend);
  std::string grasps;
  for (const auto& g : plan["grasps"])
    grasps +=
        fmt::format("{}{} {}-finger {}", grasps.empty() ? "" : ", ", g["object"].get<std::string>(),
                    g["form"].get<int>(), g["approach"].get<std::string>());
  ctx.out << fmt::format("  grasps:      {}\n", grasps);
  std::string strategies;
  for (const auto& st : plan["strategies"])
    strategies += (strategies.empty() ? "" : ", ") + st.get<std::string>();
  ctx.out << fmt::format("  strategies:  {}\n", strategies);
  // a plan names its engines only when they are not ODE alone
  if (plan.contains("engines")) {
    std::string engines;
    for (const auto& e : plan["engines"])
      engines += (engines.empty() ? "" : ", ") + e.get<std::string>();
    ctx.out << fmt::format("  engines:     {}\n", engines);
  }
  if (plan.contains("grid")) {
    const auto& g = plan["grid"];
    ctx.out << fmt::format("  grid:        x {} to {} mm, y {} to {} mm, step {} mm\n",
                           g["x_mm"][0].get<double>(), g["x_mm"][1].get<double>(),
                           g["y_mm"][0].get<double>(), g["y_mm"][1].get<double>(),
                           g["step_mm"].get<double>());
  } else {
    const auto& r = plan["random"];
    ctx.out << fmt::format("  random:      {} placements within {} mm\n", r["count"].get<int>(),
                           r["radius_mm"].get<double>());
  }
  ctx.out << fmt::format("  repetitions: {}, base seed {}\n", plan["repetitions"].get<int>(),
                         plan["seed"].get<std::uint64_t>());
  for (const auto& [k, v] : plan["controller"].items())
    ctx.out << fmt::format("  controller:  {} = {}\n", k, v.get<double>());
  if (plan.contains("sweep")) {
    for (const auto& [k, values] : plan["sweep"].items()) {
      std::vector<double> v = values.get<std::vector<double>>();
      ctx.out << fmt::format("  sweep:       {} = {}\n", k, fmt::join(v, ", "));
    }
  }
  if (plan.contains("disturbance")) {
    // the stored values; 0 is the kind's default (docs/quality.md)
    const DisturbanceParams d = campaign_disturbance(c);
    ctx.out << fmt::format(
        "  disturbance: {} after the hold, {:g} weights over {:g} s, moved beyond {:g} mm, "
        "{:g} s to recover\n",
        to_string(d.kind), d.weights(), d.ramp_or_push(), d.move_threshold * 1e3, d.recover_time);
  }
  const double fraction =
      s.progress.planned > 0 ? 100.0 * s.progress.done / s.progress.planned : 100.0;
  ctx.out << fmt::format("  progress:    {} of {} trials done ({:.1f}%)\n", s.progress.done,
                         s.progress.planned, fraction);
  for (const StrategyTally& t : s.progress.strategies)
    ctx.out << fmt::format("  {:<12} {} successes of {} attempts, {} errors, {} to run\n",
                           t.strategy + ":", t.successes, t.attempts(), t.errors,
                           t.planned - t.done());
  ctx.out << summary_text({s});
}

}  // namespace

void add_campaign_commands(CLI::App& app, CliContext& ctx) {
  auto* campaign = app.add_subcommand("campaign", "Run, list and show trial campaigns");
  campaign->require_subcommand(1);

  auto* run = campaign->add_subcommand(
      "run",
      "Store a campaign's plan, then run its unfinished trials (resumes; Ctrl-C stops "
      "after the trials in progress)");
  auto file = std::make_shared<std::string>();
  auto preset = std::make_shared<std::string>();
  auto db = std::make_shared<std::string>();
  auto jobs = std::make_shared<int>(0);
  auto new_revision = std::make_shared<bool>(false);
  auto operator_name = std::make_shared<std::string>();
  run->add_option("file", *file, "A campaign file (TOML, see docs/campaigns.md)");
  run->add_option("--preset", *preset,
                  "A shipped campaign: demo, paper-fig5, paper-side, "
                  "paper-objects, sweep-example");
  add_db_option(*run, db);
  run->add_option("--jobs,-j", *jobs,
                  "Worker threads (default: all cores; a real hand runs on one)");
  run->add_option("--operator", *operator_name,
                  "Who judges a real-hand campaign's trials (default: the campaign's operator, "
                  "else $USER)");
  run->add_flag("--new-revision", *new_revision,
                "Store a changed plan under an existing name as its next revision");
  run->callback([&ctx, file, preset, db, jobs, new_revision, operator_name] {
    run_command(ctx, *file, *preset, *db, *jobs, *new_revision, *operator_name);
  });

  auto* list = campaign->add_subcommand("list", "Every campaign with its progress and results");
  auto list_db = std::make_shared<std::string>();
  auto list_json = std::make_shared<bool>(false);
  add_db_option(*list, list_db);
  list->add_flag("--json", *list_json, "As JSON");
  list->callback([&ctx, list_db, list_json] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    list_command(ctx, *list_db, *list_json);
    ctx.status = kExitOk;
  });

  auto* show = campaign->add_subcommand("show", "A campaign's plan, progress and results so far");
  auto show_db = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  auto revision = std::make_shared<int>(0);
  auto show_json = std::make_shared<bool>(false);
  show->add_option("name", *name, "The campaign")->required()->check(not_empty("a campaign name"));
  show->add_option("--revision", *revision, "A revision other than the latest")
      ->check(positive_whole_number());
  add_db_option(*show, show_db);
  show->add_flag("--json", *show_json, "As JSON");
  show->callback([&ctx, show_db, name, revision, show_json] {
    const ReadSignals signals;  // Ctrl-C: closes the database cleanly, writes nothing
    show_command(ctx, *show_db, *name, *revision > 0 ? std::optional<int>(*revision) : std::nullopt,
                 *show_json);
    ctx.status = kExitOk;
  });
}

}  // namespace graspctl
