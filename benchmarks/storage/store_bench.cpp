// Trials stored per second by the storage layer alone: one result per BEGIN IMMEDIATE
// transaction, as the runner stores them, on a WAL file (synchronous=NORMAL) and in memory.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "storage/database.hpp"
#include "storage/trial_store.hpp"
#include "tests/support/fixtures.hpp"

namespace graspctl {
namespace {

std::vector<PlannedTrial> plan(int n) {
  std::vector<PlannedTrial> out;
  for (int i = 0; i < n; ++i) {
    PlannedTrial t;
    t.position = i;
    t.object = "glue_stick";
    t.form = 2;
    t.approach = "top";
    t.strategy = i % 2 == 0 ? "adaptive" : "non_adaptive";
    t.offset_x_mm = (i / 2) % 21 * 5.0 - 50.0;
    t.repetition = i / 42;
    t.seed = i;
    out.push_back(t);
  }
  return out;
}

StoredResult result() {
  StoredResult r;
  r.outcome = "success";
  r.wall_time_s = 4.0;
  r.approach_displacement_mm = 1.5;
  r.contact_times_s = "[0.31,0.35,null,null,null]";
  r.grasp_forces_n = "[2.1,2.0,null,null,null]";
  r.lift_height_mm = 99.0;
  return r;
}

void store_trials(benchmark::State& state, bool on_file) {
  constexpr int kTrials = 20000;
  const std::filesystem::path path = test::temp_database_path("graspctl-bench");
  Database db =
      Database::open(on_file ? path : std::filesystem::path(":memory:"), Database::Mode::kCreate);
  TrialStore store(db);
  CampaignInfo info;
  info.name = "bench";
  info.backend = "sim";
  info.placement = "grid";
  info.grid_step_mm = 5.0;
  info.plan = "{}";
  const CampaignInfo c = store.create_campaign(info, plan(kTrials));
  const std::vector<PlannedTrial> trials = store.planned_trials(c.id, true);
  const StoredResult r = result();
  std::size_t next = 0;
  for (auto _ : state) {
    if (next == trials.size()) state.SkipWithError("ran out of planned trials");
    benchmark::DoNotOptimize(store.store_result(trials[next++].id, r));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  if (on_file) {
    test::remove_database_files(path);
  }
}

void BM_StoreResultWalFile(benchmark::State& state) {
  store_trials(state, true);
}
void BM_StoreResultInMemory(benchmark::State& state) {
  store_trials(state, false);
}
BENCHMARK(BM_StoreResultWalFile)->Iterations(10000)->UseRealTime();
BENCHMARK(BM_StoreResultInMemory)->Iterations(10000)->UseRealTime();

}  // namespace
}  // namespace graspctl
