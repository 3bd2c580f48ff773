# The cost of the cluster's messages: encoding and decoding (Google Benchmark), and, with MPI,
# a trial's round trip to another rank and back through the dispatcher (run under mpirun).
graspctl_benchmark(bench_cluster_messages
  SOURCES messages_bench.cpp
  DEPENDS graspctl::cluster)
if(MPI_CXX_FOUND)
  add_executable(bench_cluster_roundtrip roundtrip_bench.cpp)
  target_link_libraries(bench_cluster_roundtrip PRIVATE graspctl::cluster_mpi graspctl_options
    fmt::fmt Threads::Threads)
endif()
