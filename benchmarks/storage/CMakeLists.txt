graspctl_benchmark(bench_storage
  SOURCES store_bench.cpp
  DEPENDS graspctl::storage graspctl_test_fixtures)
