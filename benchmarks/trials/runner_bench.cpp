// Campaign throughput (trials per second) of the runner with the real simulation, on 1 and 2
// workers: the same 8 trials (glue stick, 2 fingers, top, two offsets, two repetitions, both
// strategies) into a fresh WAL database each time. The speed-up is the ratio of the two rates.
#include <benchmark/benchmark.h>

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

void BM_CampaignThroughput(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const Campaign campaign =
      Campaign::from_toml(test::eight_trial_campaign("bench", "runner benchmark"), "bench.toml");
  check_campaign(campaign);
  const TrialFunction trial = trial_function("sim");
  const std::filesystem::path path = test::temp_database_path("graspctl-runner-bench");
  std::int64_t trials = 0;
  for (auto _ : state) {
    state.PauseTiming();
    test::remove_database_files(path);
    std::int64_t id = 0;
    {
      Database db = Database::open(path, Database::Mode::kCreate);
      TrialStore store(db);
      id = prepare_campaign(store, campaign, false).info.id;
    }
    state.ResumeTiming();
    RunOptions options;
    options.jobs = jobs;
    const RunSummary s = run_campaign(path, id, trial, options);
    trials += s.ran;
  }
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
  test::remove_database_files(path);
}
BENCHMARK(BM_CampaignThroughput)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace graspctl
