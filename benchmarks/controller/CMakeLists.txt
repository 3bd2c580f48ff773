graspctl_benchmark(bench_controller
  SOURCES hand_model_bench.cpp controller_cycle_bench.cpp
  DEPENDS graspctl::controller graspctl::protocol)
