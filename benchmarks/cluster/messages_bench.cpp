// Encoding and decoding one trial and one result message (cluster/messages.hpp): the part of a
// trial's hand-off to another rank that is the program's own, without MPI.
#include <benchmark/benchmark.h>

#include "cluster/messages.hpp"

namespace graspctl::cluster {
namespace {

TrialSpec spec() {
  TrialSpec s;
  s.object = "glue_stick";
  s.form = 3;
  s.offset_x = 0.015;
  s.seed = 123456789;
  s.params = {{"grasp_stiffness", 110.0}, {"controller.closing_speed", 0.05}};
  return s;
}

TrialResult result() {
  TrialResult r;
  r.outcome = Outcome::kFailure;
  r.failure_reason = "slid_out";
  r.metrics.contact_time = {0.8, kNotSeen, 0.7, 0.9, kNotSeen};
  return r;
}

void BM_TrialEncodeDecode(benchmark::State& state) {
  const TrialSpec s = spec();
  for (auto _ : state) {
    const Message m = decode(encode_trial(1, s));
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_TrialEncodeDecode);

void BM_ResultEncodeDecode(benchmark::State& state) {
  const TrialResult r = result();
  for (auto _ : state) {
    const Message m = decode(encode_result(1, r));
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_ResultEncodeDecode);

}  // namespace
}  // namespace graspctl::cluster
