// Milliseconds per 1024x1024 success map and per snapshot, rendered off screen with OSMesa
// (llvmpipe), with and without the PNG encoding.
#include <benchmark/benchmark.h>

#include <cmath>

#include "render/snapshot.hpp"
#include "render/success_map.hpp"

namespace graspctl::render {
namespace {

// the paper's grid: +-50 mm in 5 mm steps, 10 trials per cell and strategy
SuccessMap grid_map() {
  SuccessMap map;
  map.title = "glue stick, 2 fingers, top";
  map.step = 0.005;
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) {
      MapCell c;
      c.offset = {i * 0.005, j * 0.005};
      c.adaptive_attempts = c.non_adaptive_attempts = 10;
      const double r = c.offset.lpNorm<Eigen::Infinity>();
      c.adaptive_successes = r <= 0.045 ? 10 - std::abs(i + j) % 3 : 0;
      c.non_adaptive_successes = r <= 0.015 ? 10 : 0;
      map.cells.push_back(c);
    }
  }
  map.object = {true, {0.015, 0.015}};
  map.footprints = {{{-0.06, 0}, {0.009, 0.009}, 0}, {{0.06, 0}, {0.009, 0.009}, 0}};
  map.trajectories = {{{-0.06, 0}, {-0.024, 0}}, {{0.06, 0}, {0.024, 0}}};
  return map;
}

// a five-finger hand of capsules and spheres over an object on a table: 23 shapes
Scene hand_scene() {
  Scene s;
  s.caption = "adaptive, t = 1.20 s";
  auto add = [&](const char* body, Primitive p, const Eigen::Vector3d& size,
                 const Eigen::Vector3d& at, Color c) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = at;
    s.shapes.push_back({body, p, size, pose, c});
  };
  add("table", Primitive::kBox, {0.8, 0.8, 0.04}, {0, 0, -0.02}, {0.55f, 0.45f, 0.35f, 1});
  add("object", Primitive::kCylinder, {0.025, 0.025, 0.2}, {0, 0, 0.1}, {0.2f, 0.5f, 0.9f, 1});
  add("palm", Primitive::kBox, {0.09, 0.11, 0.03}, {0, 0, 0.3}, {0.75f, 0.77f, 0.8f, 1});
  for (int f = 0; f < 5; ++f) {
    const double x = f == 0 ? -0.04 : 0.04;
    const double y = f == 0 ? 0.035 : 0.045 - 0.03 * (f - 1);
    for (int l = 0; l < 3; ++l) {
      add("link", Primitive::kCapsule, {0.009, 0.009, 0.03}, {x, y, 0.26 - 0.04 * l},
          {0.75f, 0.77f, 0.8f, 1});
    }
    add("tip", Primitive::kSphere, {0.009, 0.009, 0.009}, {x, y, 0.14}, {0.3f, 0.3f, 0.3f, 1});
  }
  return s;
}

void BM_Map1024(benchmark::State& state) {
  const SuccessMap map = grid_map();
  for (auto _ : state)
    benchmark::DoNotOptimize(render_success_map(map, 1024, 1024));
  state.SetLabel("441 cells, ms per map");
}
BENCHMARK(BM_Map1024)->Unit(benchmark::kMillisecond);

void BM_Map1024WithPng(benchmark::State& state) {
  const SuccessMap map = grid_map();
  for (auto _ : state)
    benchmark::DoNotOptimize(encode_png(render_success_map(map, 1024, 1024)));
}
BENCHMARK(BM_Map1024WithPng)->Unit(benchmark::kMillisecond);

void BM_Snapshot1024x768(benchmark::State& state) {
  const Scene scene = hand_scene();
  const View view = View::three_quarter(scene);
  for (auto _ : state)
    benchmark::DoNotOptimize(render_snapshot(scene, view, 1024, 768));
  state.SetLabel("23 shapes, ms per snapshot");
}
BENCHMARK(BM_Snapshot1024x768)->Unit(benchmark::kMillisecond);

void BM_Snapshot1024x768WithPng(benchmark::State& state) {
  const Scene scene = hand_scene();
  const View view = View::three_quarter(scene);
  for (auto _ : state) {
    benchmark::DoNotOptimize(encode_png(render_snapshot(scene, view, 1024, 768)));
  }
}
BENCHMARK(BM_Snapshot1024x768WithPng)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspctl::render
