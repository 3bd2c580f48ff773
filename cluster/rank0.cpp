#include "cluster/rank0.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <iostream>
#include <thread>
#include <variant>

#include "cluster/data_fingerprint.hpp"
#include "cluster/dispatcher.hpp"
#include "console/db_option.hpp"
#include "console/progress_reporter.hpp"
#include "console/stop_signals.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "storage/runner_claims.hpp"
#include "storage/trial_store.hpp"
#include "trials/backend.hpp"
#include "trials/campaign.hpp"
#include "trials/runner.hpp"

namespace graspctl::cluster {
namespace {

constexpr auto kWaitStep = std::chrono::milliseconds(1);

// every rank with its hello, rank 0 first
std::vector<RankInfo> gather_hellos(const MpiSession& session, MpiLink& link, int rank0_jobs) {
  std::vector<RankInfo> ranks(static_cast<std::size_t>(session.size()));
  const ProcessIdentity self = this_process();
  ranks[0] = {0, self.host, self.pid, rank0_jobs, data_fingerprint(data_dir()), usable_cores()};
  for (int missing = session.size() - 1; missing > 0;) {
    std::optional<Received> r = link.poll();
    if (!r) {
      std::this_thread::sleep_for(kWaitStep);
      continue;
    }
    if (r->message.kind != MessageKind::kHello)
      throw MessageError(fmt::format("rank {} sent a {} message first (expected its hello)",
                                     r->from, to_string(r->message.kind)));
    const auto& h = std::get<Hello>(r->message.body);
    ranks[static_cast<std::size_t>(r->from)] = {r->from, h.host, h.pid, h.jobs, h.data, h.cores};
    --missing;
  }
  return ranks;
}

// every rank's trials read the same hand model and object catalogue as rank 0's would
void check_same_data(const std::vector<RankInfo>& ranks) {
  for (const RankInfo& r : ranks)
    if (r.data != ranks.front().data)
      throw ConfigError(fmt::format(
          "rank {} on {} (pid {}) reads another hand model or object catalogue than rank 0 on {} "
          "(the files hands/dlr_hit2.toml and objects.toml of their data folders differ): its "
          "trials would not be the ones rank 0 plans; install the same graspctl and data files on "
          "every node",
          r.rank, r.host, r.pid, ranks.front().host));
}

// tells every other rank to end, and waits for each one's last word (what else still comes
// answers trials that no longer matter)
void stop_ranks(const MpiSession& session, MpiLink& link) {
  for (int r = 1; r < session.size(); ++r)
    link.send(r, encode_control(MessageKind::kStop));
  for (int byes = session.size() - 1; byes > 0;) {
    std::optional<Received> r = link.poll();
    if (!r) {
      link.progress();
      std::this_thread::sleep_for(kWaitStep);
    } else if (r->message.kind == MessageKind::kBye) {
      --byes;
    }
  }
}

// the campaign stored and checked, as the local runner has it before it runs
PreparedCampaign prepare(const MpiRunOptions& options, std::ostream& err) {
  const Campaign campaign =
      options.file.empty() ? Campaign::preset(options.preset) : Campaign::from_file(options.file);
  check_campaign(campaign);
  if (is_real_hand(campaign.backend))
    throw ConfigError(fmt::format(
        "campaign '{}': backend '{}' is one hand with an operator at its terminal, which MPI "
        "cannot share out; run it with graspctl campaign run",
        campaign.name, campaign.backend));
  const std::filesystem::path db_path = resolve_db_path(options.db);
  Database db = Database::open(db_path, Database::Mode::kCreate);
  TrialStore store(db);
  PreparedCampaign prepared = prepare_campaign(
      store, campaign, options.new_revision ? Revision::kNewIfChanged : Revision::kResume);
  const CampaignProgress p = store.progress(prepared.info.id);
  if (prepared.created)
    err << fmt::format("campaign {} revision {}: stored the plan of {} trials in {}\n",
                       campaign.name, prepared.info.revision, p.planned, db_path.string());
  else
    err << fmt::format("campaign {} revision {}: {} of {} trials done, resuming\n", campaign.name,
                       prepared.info.revision, p.done, p.planned);
  return prepared;
}

// runs the campaign through the local runner on a thread of its own while this thread serves
// the ranks; rethrows what the runner threw
RunSummary run_on_ranks(const std::filesystem::path& db_path, std::int64_t campaign_id,
                        Dispatcher& dispatcher, std::ostream& err) {
  ProgressReporter progress(err, &err == &std::cerr && isatty(STDERR_FILENO) == 1);
  StopSignals signals;
  RunOptions run;
  run.jobs = dispatcher.slots();
  run.stop = &g_stop;
  run.on_progress = [&](const RunProgress& p) {
    progress.update(p, "trials per rank " + per_rank_counts(dispatcher.ranks()));
  };
  run.on_notice = [&](const std::string& line) { progress.note(line); };
  RunSummary summary;
  std::exception_ptr error;
  std::atomic<bool> finished{false};
  std::thread runner([&] {
    try {
      summary = run_campaign(db_path, campaign_id, dispatcher.trial_function(), run);
    } catch (...) {
      error = std::current_exception();
    }
    finished = true;
    dispatcher.wake();
  });
  dispatcher.serve(finished, g_abort);
  runner.join();
  progress.finish();
  if (error) std::rethrow_exception(error);
  return summary;
}

void say_ranks(const std::vector<RankInfo>& ranks, std::ostream& err) {
  for (const RankInfo& r : ranks) {
    err << fmt::format("rank {} on {} (pid {}): {} trial{} at a time, {} core{}\n", r.rank, r.host,
                       r.pid, r.jobs, r.jobs == 1 ? "" : "s", r.cores, r.cores == 1 ? "" : "s");
    if (const std::string warning = binding_warning(r); !warning.empty())
      err << "graspctl-mpi: " << warning << "\n";
  }
}

int report(const RunSummary& summary, const std::vector<RankInfo>& ranks, int slots,
           const std::filesystem::path& db_path, std::int64_t campaign_id, std::ostream& out,
           std::ostream& err) {
  err << fmt::format(
      "ran {} trials on {} rank{} ({} thread{}) in {:.1f} s ({:.2f} trials/s); "
      "trials per rank {}\n",
      summary.ran, ranks.size(), ranks.size() == 1 ? "" : "s", slots, slots == 1 ? "" : "s",
      summary.elapsed, summary.elapsed > 0 ? summary.ran / summary.elapsed : 0.0,
      per_rank_counts(ranks));
  if (summary.remaining > 0) {
    std::string elsewhere;
    for (const RunnerRecord& r : summary.others)
      if (r.claims > 0) elsewhere += fmt::format("; {} runs {} of them", describe(r), r.claims);
    err << fmt::format("stopped: {} of {} trials remain{}; run the same command again to resume\n",
                       summary.remaining, summary.planned, elsewhere);
    return kExitInterrupted;
  }
  Database db = Database::open(db_path, Database::Mode::kReadOnly);
  const CampaignProgress p = TrialStore(db).progress(campaign_id);
  out << fmt::format("campaign {} revision {}: all {} trials done", p.campaign.name,
                     p.campaign.revision, p.planned);
  for (const StrategyTally& t : p.strategies)
    out << fmt::format(", {} {}/{}", t.strategy, t.successes, t.attempts());
  out << "\n";
  return 0;
}

}  // namespace

int run_rank0(const MpiSession& session, MpiLink& link, const MpiRunOptions& options,
              std::ostream& out, std::ostream& err) {
  const int own_jobs = options.rank0_jobs >= 0 ? options.rank0_jobs
                                               : rank_jobs(options.jobs, usable_cores(),
                                                           std::thread::hardware_concurrency(),
                                                           session.ranks_on_this_node());
  const std::vector<RankInfo> ranks = gather_hellos(session, link, own_jobs);
  PreparedCampaign prepared;
  try {
    int slots = 0;
    for (const RankInfo& r : ranks)
      slots += r.jobs;
    if (slots == 0)
      throw ConfigError(
          "--rank0-jobs 0 and no other rank: nobody would run a trial (start more ranks, or give "
          "rank 0 threads)");
    check_same_data(ranks);
    prepared = prepare(options, err);
  } catch (const Error& e) {
    err << "graspctl-mpi: " << e.what() << "\n";
    stop_ranks(session, link);
    return 2;
  }
  for (int r = 1; r < session.size(); ++r)
    link.send(r, encode_control(MessageKind::kStart));
  say_ranks(ranks, err);
  Dispatcher dispatcher(link, ranks, [](const TrialSpec& spec) {
    TrialOptions trial;
    trial.stop = &g_abort;
    return run_trial(spec, trial);
  });
  const std::filesystem::path db_path = resolve_db_path(options.db);
  int status = 0;
  try {
    const RunSummary summary = run_on_ranks(db_path, prepared.info.id, dispatcher, err);
    status = report(summary, dispatcher.ranks(), dispatcher.slots(), db_path, prepared.info.id, out,
                    err);
  } catch (const Error& e) {
    err << "graspctl-mpi: " << e.what() << "\n";
    status = 2;
  } catch (const std::exception& e) {
    err << "graspctl-mpi: internal error: " << e.what() << "\n";
    status = 1;
  }
  stop_ranks(session, link);
  return status;
}

}  // namespace graspctl::cluster
