# The tests of cluster/: the message layout (no MPI needed), and graspctl-mpi under mpirun
# against the local runner, which skip (saying why) only when configure found no MPI.
graspctl_test(cluster_tests
  SOURCES messages_test.cpp rank_info_test.cpp command_line_test.cpp
  DEPENDS graspctl::cluster)

graspctl_test(cluster_mpi_tests
  SOURCES mpi_campaign_test.cpp
  DEPENDS graspctl_reliability_child graspctl_test_support fmt::fmt SQLite::SQLite3
  LABELS integration
  TIMEOUT 240
  # graspctl-mpi under mpirun (Release pass only): under LeakSanitizer, Open MPI's run-time
  # leaks at exit, from plugins it has already unloaded, so no suppression can name them;
  # graspctl-mpi's own code (messages, ranks, command line) runs under the sanitizers in
  # cluster_tests
  LONG MpiCampaign.*)
add_dependencies(cluster_mpi_tests graspctl-mpi)
if(MPI_CXX_FOUND)
  target_compile_definitions(cluster_mpi_tests PRIVATE GRASPCTL_HAVE_MPI=1
    GRASPCTL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
else()
  target_compile_definitions(cluster_mpi_tests PRIVATE GRASPCTL_HAVE_MPI=0 GRASPCTL_MPIEXEC="")
endif()
target_compile_definitions(cluster_mpi_tests PRIVATE
  GRASPCTL_MPI_BINARY="$<TARGET_FILE:graspctl-mpi>")
