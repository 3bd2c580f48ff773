// Encoding and decoding one frame of the hand's protocol, and one whole FD cycle (5 state
// frames and a command) as the host handles it.
#include <benchmark/benchmark.h>

#include <random>

#include "drivers/can_protocol.hpp"

namespace graspctl::can {
namespace {

FingerStateMsg sample_state() {
  FingerStateMsg m;
  m.seq = 12345;
  m.mode = HandMode::kEnabled;
  m.finger = 2;
  m.q = {0.1, 0.7, 0.4};
  m.dq = {-0.2, 1.5, 0.3};
  m.tau = {0.01, -0.2, 0.15};
  return m;
}

CommandMsg sample_command() {
  CommandMsg m;
  m.seq = 999;
  m.finger_count = 5;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> t(-1.0, 1.0);
  for (auto& finger : m.tau) {
    for (double& v : finger)
      v = t(rng);
  }
  return m;
}

void BM_EncodeStateFd(benchmark::State& st) {
  const FingerStateMsg m = sample_state();
  Frame out[3];
  for (auto _ : st) {
    benchmark::DoNotOptimize(encode_state(BusMode::kFd, m, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodeStateFd);

void BM_DecodeStateFd(benchmark::State& st) {
  Frame f[3];
  encode_state(BusMode::kFd, sample_state(), f);
  FingerStateMsg m;
  for (auto _ : st) {
    benchmark::DoNotOptimize(decode_state(f[0], m));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DecodeStateFd);

void BM_EncodeCommandFd(benchmark::State& st) {
  const CommandMsg m = sample_command();
  Frame f;
  for (auto _ : st) {
    encode_command(BusMode::kFd, m, f);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodeCommandFd);

void BM_DecodeCommandFd(benchmark::State& st) {
  Frame f;
  encode_command(BusMode::kFd, sample_command(), f);
  CommandMsg m;
  for (auto _ : st) {
    benchmark::DoNotOptimize(decode_command(f, m));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_DecodeCommandFd);

void BM_EncodeStateClassic(benchmark::State& st) {
  const FingerStateMsg m = sample_state();
  Frame out[3];
  for (auto _ : st) {
    benchmark::DoNotOptimize(encode_state(BusMode::kClassic, m, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EncodeStateClassic);

void BM_ClassifyAndDecodeFdCycle(benchmark::State& st) {
  Frame frames[6];
  for (int i = 0; i < 5; ++i) {
    FingerStateMsg m = sample_state();
    m.finger = i;
    encode_state(BusMode::kFd, m, &frames[i]);
  }
  encode_command(BusMode::kFd, sample_command(), frames[5]);
  FingerStateMsg s;
  CommandMsg c;
  for (auto _ : st) {
    for (int i = 0; i < 5; ++i) {
      benchmark::DoNotOptimize(classify(frames[i]));
      benchmark::DoNotOptimize(decode_state(frames[i], s));
    }
    benchmark::DoNotOptimize(decode_command(frames[5], c));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ClassifyAndDecodeFdCycle);

}  // namespace
}  // namespace graspctl::can
