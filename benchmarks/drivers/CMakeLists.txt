graspctl_benchmark(bench_drivers
  SOURCES can_protocol_bench.cpp
  DEPENDS graspctl::drivers)
