// Where a trial's physics time goes: for each Fig. 5 and Fig. 7 setting, one trial stepped with an
// observer that records, per stage of the script, the constraint rows of each step (sim::StepLoad:
// the hand's joints and the contacts by the bodies they join) and the wall time per physics step.
// The floor to compare against: the bare hand (no object, so no contacts) held open. Each on every
// engine the build has (the last argument: 0 ODE, 1 MuJoCo; StepLoad counts ODE's row model on
// both).
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <optional>
#include <string>

#include "controller/grasp_plan.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "protocol/object_catalogue.hpp"
#include "sim/scene.hpp"
#include "sim/trial.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kStages = 6;
constexpr std::array<const char*, kStages> kStageNames = {"settle",  "approach", "close",
                                                          "squeeze", "lift",     "hold"};

struct StageCost {
  double cycles = 0, rows = 0, contacts = 0, finger_object = 0, object_table = 0, seconds = 0;
};

void report(benchmark::State& state, const std::array<StageCost, kStages>& cost, int steps) {
  double cycles = 0, seconds = 0;
  for (int s = 0; s < kStages; ++s) {
    const StageCost& c = cost[static_cast<std::size_t>(s)];
    cycles += c.cycles;
    seconds += c.seconds;
    if (c.cycles == 0) continue;
    const std::string n = kStageNames[static_cast<std::size_t>(s)];
    state.counters[n + "_steps"] = c.cycles * steps;
    state.counters[n + "_rows"] = c.rows / c.cycles;
    state.counters[n + "_contacts"] = c.contacts / c.cycles;
    state.counters[n + "_us_per_step"] = 1e6 * c.seconds / (c.cycles * steps);
  }
  state.counters["us_per_step"] = 1e6 * seconds / (cycles * steps);
}

// one trial of a setting, timed per stage
void BM_TrialStepCost(benchmark::State& state, graspctl::TrialSpec spec) {
  spec.engine = static_cast<graspctl::Engine>(state.range(0));
  if (!graspctl::sim::engine_available(spec.engine)) {
    state.SkipWithError("the engine is not in this build");
    return;
  }
  std::array<StageCost, kStages> cost{};
  int steps = 1;
  for (auto _ : state) {
    cost = {};
    // timed from the first cycle on: the trial's set-up (planning, building the world) is not a
    // step
    std::optional<Clock::time_point> last;
    graspctl::TrialOptions options;
    options.observer = [&](const graspctl::TrialCycle& c) {
      const Clock::time_point now = Clock::now();
      if (!last) {
        last = now;
        return;
      }
      StageCost& s = cost[static_cast<std::size_t>(c.stage)];
      const graspctl::sim::StepLoad& load = c.scene->step_load();
      s.cycles += 1;
      s.rows += load.rows();
      s.contacts += load.contacts();
      s.finger_object += load.finger_object;
      s.object_table += load.object_table;
      s.seconds += std::chrono::duration<double>(now - *last).count();
      last = now;
    };
    const graspctl::TrialResult r = graspctl::run_trial(spec, options);
    benchmark::DoNotOptimize(r.outcome);
  }
  steps = static_cast<int>(std::lround(0.001 / graspctl::sim::PhysicsParams{}.step));
  report(state, cost, steps);
}

graspctl::TrialSpec setting(const char* object, int form, graspctl::Approach approach,
                            graspctl::Strategy strategy, double offset_x) {
  graspctl::TrialSpec spec;
  spec.object = object;
  spec.form = form;
  spec.approach = approach;
  spec.strategy = strategy;
  spec.offset_x = offset_x;
  spec.seed = 1;
  return spec;
}

using graspctl::Approach;
using graspctl::Strategy;
BENCHMARK_CAPTURE(BM_TrialStepCost, glue_2f_top_adaptive_0mm,
                  setting("glue_stick", 2, Approach::kTop, Strategy::kAdaptive, 0.0))
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_TrialStepCost, glue_3f_top_adaptive_0mm,
                  setting("glue_stick", 3, Approach::kTop, Strategy::kAdaptive, 0.0))
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_TrialStepCost, spray_5f_top_adaptive_10mm,
                  setting("spray_bottle", 5, Approach::kTop, Strategy::kAdaptive, 0.01))
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_TrialStepCost, spray_5f_top_non_adaptive_30mm,
                  setting("spray_bottle", 5, Approach::kTop, Strategy::kNonAdaptive, 0.03))
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_TrialStepCost, glue_2f_side_adaptive_0mm,
                  setting("glue_stick", 2, Approach::kSide, Strategy::kAdaptive, 0.0))
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// the floor: the hand of a form, no object, held at its open posture by a joint PD
void BM_BareHandStep(benchmark::State& state) {
  const graspctl::HandModel& hand = graspctl::default_hand_model();
  const int form = static_cast<int>(state.range(0));
  const auto engine = static_cast<graspctl::Engine>(state.range(1));
  if (!graspctl::sim::engine_available(engine)) {
    state.SkipWithError("the engine is not in this build");
    return;
  }
  const auto& objects = graspctl::ObjectCatalogue::default_catalogue();
  const graspctl::GraspPlan plan = graspctl::plan_grasp(
      hand, form, graspctl::Approach::kTop,
      graspctl::expected_object(objects.get(form == 5 ? "spray_bottle" : "glue_stick")));
  graspctl::sim::SceneSetup setup;
  setup.hand = &hand;
  setup.world_T_palm = plan.object_T_palm;
  setup.q_initial = plan.open_posture();
  for (int k = 0; k < plan.form_size; ++k)
    setup.fingers.push_back(plan.form[static_cast<std::size_t>(k)]);
  const auto owned = graspctl::sim::make_scene(setup, graspctl::sim::PhysicsParams{}, engine);
  graspctl::sim::Scene& scene = *owned;
  graspctl::FingerMatrix q, dq, tau;
  double rows = 0;
  for (auto _ : state) {
    scene.joint_state(q, dq);
    tau = 0.5 * (setup.q_initial - q) - 0.002 * dq;
    if (scene.step(tau) != graspctl::sim::PhysicsStatus::kOk) {
      static std::string why;
      why = "the bare hand blew up at t = " + std::to_string(scene.time()) +
            " s, q = " + std::to_string(q.norm()) + ", tau = " + std::to_string(tau.norm());
      state.SkipWithError(why.c_str());
      break;
    }
    rows += scene.step_load().rows();
  }
  state.counters["rows"] = rows / static_cast<double>(state.iterations());
  state.counters["us_per_step"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BareHandStep)->ArgsProduct({{2, 3, 5}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace
