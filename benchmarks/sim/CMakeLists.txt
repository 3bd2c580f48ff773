graspctl_benchmark(bench_sim
  SOURCES trial_bench.cpp step_cost_bench.cpp
  DEPENDS graspctl::sim)
