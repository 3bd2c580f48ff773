graspctl_benchmark(bench_render
  SOURCES render_bench.cpp
  DEPENDS graspctl::render)
