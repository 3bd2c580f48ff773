// One whole two-finger glue-stick trial per iteration: in process, through wire_link (the
// protocol's quantisation in process) and through the CAN link on the in-process virtual bus (FD,
// 1 kHz, the lockstep emulator in its own thread). Wall time per trial and the real-time factor.
#include <benchmark/benchmark.h>

#include "sim/trial.hpp"
#include "trials/can_link.hpp"

namespace {

void BM_GlueStickTrial(benchmark::State& state) {
  graspctl::TrialSpec spec;
  spec.object = "glue_stick";
  spec.form = 2;
  spec.seed = 3;
  graspctl::TrialOptions options;
  if (state.range(0) == 1) options.hand_link = graspctl::wire_link();
  if (state.range(0) == 2) options.hand_link = graspctl::can_link({});
  double simulated = 0.0, total = 0.0;
  for (auto _ : state) {
    const graspctl::TrialResult r = graspctl::run_trial(spec, options);
    simulated += r.metrics.simulated_time;
    total += r.timing.total;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sim_s"] = simulated / n;
  state.counters["wall_s"] = total / n;
  state.counters["rtf"] = simulated / total;
}
// 0: in process, 1: wire_link, 2: CAN link on the virtual bus
BENCHMARK(BM_GlueStickTrial)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
