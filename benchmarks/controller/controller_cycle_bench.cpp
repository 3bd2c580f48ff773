// One full control cycle of the five-finger grasp (every spring, its damping, gravity
// compensation and torque feedback), its parts, and planning a grasp.
#include <benchmark/benchmark.h>

#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/kinematics.hpp"
#include "protocol/data_files.hpp"

namespace {

using namespace graspctl;

const ExpectedObject kBottle{0.025, 0.22, 0.13};

// a five-finger controller in the given phase, and a measured state near the planned grasp
struct Fixture {
  const HandModel& model = default_hand_model();
  GraspPlan plan = plan_grasp(model, 5, Approach::kTop, kBottle);
  ControllerParams params;
  HandState state;

  Fixture() {
    params.torque_feedback_gain = 1.5;  // the feedback term is computed, not skipped
    state.finger_count = model.finger_count();
    for (int f = 0; f < model.finger_count(); ++f)
      state.q.col(f) = plan.fingers[static_cast<std::size_t>(f)].q_grasp;
    state.dq.setConstant(0.01);
    state.tau.setConstant(0.05);  // above the threshold: every finger comes into contact
  }
};

void BM_FiveFingerCycleGrasped(benchmark::State& st) {
  Fixture fx;
  GraspController c(fx.model, fx.plan, Strategy::kAdaptive, fx.params);
  c.set_gravity(Eigen::Vector3d(0, 0, kStandardGravity));
  TorqueCommand cmd;
  c.start_closing(0.0);
  HandState s = fx.state;
  for (int i = 0; i < 200 && c.phase() != GraspPhase::kGrasped; ++i) {
    s.time = i * 1e-3;
    c.step(s, cmd);
  }
  if (c.phase() != GraspPhase::kGrasped) st.SkipWithError("the fixture did not reach kGrasped");
  for (auto _ : st) {
    s.time += 1e-3;
    benchmark::DoNotOptimize(c.step(s, cmd));
    benchmark::DoNotOptimize(cmd.tau.data());
  }
  st.counters["springs"] = c.diagnostics().spring_count;
}
BENCHMARK(BM_FiveFingerCycleGrasped);

void BM_FiveFingerCycleApproach(benchmark::State& st) {
  Fixture fx;
  GraspController c(fx.model, fx.plan, Strategy::kAdaptive, fx.params);
  TorqueCommand cmd;
  c.start_closing(0.0);
  HandState s = fx.state;
  s.tau.setZero();
  for (auto _ : st) {
    s.time += 1e-6;  // stays on the trajectories
    benchmark::DoNotOptimize(c.step(s, cmd));
    benchmark::DoNotOptimize(cmd.tau.data());
  }
}
BENCHMARK(BM_FiveFingerCycleApproach);

void BM_HandKinematics(benchmark::State& st) {
  Fixture fx;
  HandKinematics k;
  for (auto _ : st) {
    compute_hand_kinematics(fx.model, fx.state.q, fx.state.dq, k);
    benchmark::DoNotOptimize(k[0].mass.data());
  }
}
BENCHMARK(BM_HandKinematics);

void BM_PlanGrasp(benchmark::State& st) {
  const HandModel& model = default_hand_model();
  for (auto _ : st)
    benchmark::DoNotOptimize(plan_grasp(model, 5, Approach::kTop, kBottle));
}
BENCHMARK(BM_PlanGrasp)->Unit(benchmark::kMillisecond);

}  // namespace
