// One whole 5-finger trial (the spray bottle, top grasp) on each engine the build has: wall time
// per trial, the real-time factor (simulated seconds per wall-clock second), and the physics and
// the controller timed separately. Arguments: strategy (0 adaptive, 1 non-adaptive), engine (0
// ode, 1 mujoco).
#include <benchmark/benchmark.h>

#include "sim/scene.hpp"
#include "sim/trial.hpp"

namespace {

void BM_FiveFingerTrial(benchmark::State& state) {
  graspctl::TrialSpec spec;
  spec.object = "spray_bottle";
  spec.form = 5;
  spec.strategy =
      state.range(0) == 0 ? graspctl::Strategy::kAdaptive : graspctl::Strategy::kNonAdaptive;
  spec.offset_x = 0.01;
  spec.engine = static_cast<graspctl::Engine>(state.range(1));
  if (!graspctl::sim::engine_available(spec.engine)) {
    state.SkipWithError("the engine is not in this build");
    return;
  }
  double simulated = 0.0, physics = 0.0, controller = 0.0, total = 0.0;
  for (auto _ : state) {
    const graspctl::TrialResult r = graspctl::run_trial(spec);
    simulated += r.metrics.simulated_time;
    physics += r.timing.physics;
    controller += r.timing.controller;
    total += r.timing.total;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sim_s"] = simulated / n;
  state.counters["wall_s"] = total / n;
  state.counters["physics_s"] = physics / n;
  state.counters["controller_s"] = controller / n;
  state.counters["rtf"] = simulated / total;
}
BENCHMARK(BM_FiveFingerTrial)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
