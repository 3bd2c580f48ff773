// Campaign throughput (trials per second) of the runner with the real simulation, on 1 and 2
// workers: the same 8 trials (glue stick, 2 fingers, top, two offsets, two repetitions, both
// strategies) into a fresh WAL database each time, and the demo preset (90 trials: the 2-, 3- and
// 5-finger top grasps) with its trials per second per outcome and the simulated time per trial.
// The speed-up from 1 to 2 workers is the ratio of the two rates.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "sim/trial.hpp"
#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/fixtures.hpp"
#include "trials/backend.hpp"
#include "trials/campaign.hpp"
#include "trials/runner.hpp"

namespace graspctl {
namespace {

// runs the campaign into a fresh database per iteration on state.range(0) workers; returns the
// database of the last one (the caller removes it)
std::filesystem::path run_each_iteration(benchmark::State& state, const Campaign& campaign) {
  const int jobs = static_cast<int>(state.range(0));
  check_campaign(campaign);
  const TrialFunction trial = trial_function("sim");
  std::filesystem::path path = test::temp_database_path("graspctl-runner-bench");
  std::int64_t trials = 0;
  for (auto _ : state) {
    state.PauseTiming();
    test::remove_database_files(path);
    std::int64_t id = 0;
    {
      Database db = Database::open(path, Database::Mode::kCreate);
      TrialStore store(db);
      id = prepare_campaign(store, campaign, Revision::kResume).info.id;
    }
    state.ResumeTiming();
    RunOptions options;
    options.jobs = jobs;
    const RunSummary s = run_campaign(path, id, trial, options);
    trials += s.ran;
  }
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
  return path;
}

void BM_CampaignThroughput(benchmark::State& state) {
  const Campaign campaign =
      Campaign::from_toml(test::eight_trial_campaign("bench", "runner benchmark"), "bench.toml");
  test::remove_database_files(run_each_iteration(state, campaign));
}
BENCHMARK(BM_CampaignThroughput)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// the demo preset, with what its trials did: per outcome the share of trials and the mean
// simulated time (a trial that ended once decided is shorter than the script)
void BM_DemoCampaign(benchmark::State& state) {
  const std::filesystem::path path = run_each_iteration(state, Campaign::preset("demo"));
  {
    Database db = Database::open(path, Database::Mode::kReadOnly);
    for (const auto& [outcome, plural] :
         {std::pair{"success", "successes"}, {"failure", "failures"}, {"error", "errors"}}) {
      const std::string where = fmt::format("FROM results WHERE outcome = '{}'", outcome);
      state.counters[plural] =
          static_cast<double>(db.scalar_int("SELECT count(*) " + where).value_or(0));
      state.counters[std::string(outcome) + "_sim_s"] =
          1e-3 * static_cast<double>(
                     db.scalar_int("SELECT CAST(avg(simulated_time_s) * 1000 AS INTEGER) " + where)
                         .value_or(0));
    }
  }
  test::remove_database_files(path);
}
BENCHMARK(BM_DemoCampaign)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace graspctl
