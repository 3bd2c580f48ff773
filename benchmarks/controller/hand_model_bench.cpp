// Loading the hand model file, and clamping one command to the torque limits.
#include <benchmark/benchmark.h>

#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"
#include "protocol/data_files.hpp"

namespace {

void BM_LoadHandModel(benchmark::State& state) {
  const auto path = graspctl::data_dir() / "hands" / "dlr_hit2.toml";
  for (auto _ : state)
    benchmark::DoNotOptimize(graspctl::HandModel::from_file(path));
}
BENCHMARK(BM_LoadHandModel);

void BM_ClampCommand(benchmark::State& state) {
  const graspctl::HandModel& model = graspctl::default_hand_model();
  graspctl::TorqueCommand cmd;
  cmd.finger_count = model.finger_count();
  cmd.tau.setConstant(2.0);
  for (auto _ : state) {
    graspctl::TorqueCommand c = cmd;
    benchmark::DoNotOptimize(graspctl::clamp_to_limits(model, c));
  }
}
BENCHMARK(BM_ClampCommand);

}  // namespace
