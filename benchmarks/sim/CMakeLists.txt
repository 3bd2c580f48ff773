graspctl_benchmark(bench_sim
  SOURCES trial_bench.cpp
  DEPENDS graspctl::sim)
