graspctl_benchmark(bench_drivers
  SOURCES can_protocol_bench.cpp
  DEPENDS graspctl::drivers)
graspctl_benchmark(bench_can_link
  SOURCES can_link_bench.cpp
  DEPENDS graspctl::trials)
