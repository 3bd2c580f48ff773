graspctl_benchmark(bench_trials
  SOURCES runner_bench.cpp
  DEPENDS graspctl::trials graspctl_test_fixtures fmt::fmt)
