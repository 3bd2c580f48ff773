# Campaigns across machines on MPI (docs/cluster.md). graspctl_cluster holds what needs no MPI:
# the message layout, the ranks' bookkeeping, the command line. graspctl_cluster_mpi (only when
# Open MPI was found) holds the ranks' parts. graspctl-mpi is built with or without MPI: without it,
# it has the same command line and refuses to run (exit status 2).
graspctl_library(cluster
  SOURCES wire.cpp messages.cpp rank_info.cpp command_line.cpp data_fingerprint.cpp
  DEPENDS graspctl::trials graspctl::console CLI11::CLI11 fmt::fmt)

add_executable(graspctl-mpi main.cpp)
target_link_libraries(graspctl-mpi PRIVATE graspctl::cluster graspctl_options)
if(MPI_CXX_FOUND)
  graspctl_library(cluster_mpi
    SOURCES mpi_link.cpp dispatcher.cpp worker_rank.cpp rank0.cpp mpi_campaign.cpp
    DEPENDS graspctl::cluster MPI::MPI_CXX
    PRIVATE_DEPENDS fmt::fmt Threads::Threads)
  target_link_libraries(graspctl-mpi PRIVATE graspctl::cluster_mpi)
  target_compile_definitions(graspctl-mpi PRIVATE GRASPCTL_HAVE_MPI=1)
else()
  target_compile_definitions(graspctl-mpi PRIVATE GRASPCTL_HAVE_MPI=0)
endif()
