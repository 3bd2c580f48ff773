# Campaigns across machines on MPI (docs/cluster.md). The library holds what needs no MPI: the
# message layout, the progress line, the command line. graspctl-mpi is built with or without
# Open MPI: without it, it has the same command line and refuses to run (exit status 2).
graspctl_library(cluster
  SOURCES wire.cpp messages.cpp progress.cpp rank_info.cpp command_line.cpp
  DEPENDS graspctl::trials graspctl::console CLI11::CLI11 fmt::fmt)

set(GRASPCTL_MPI_SOURCES main.cpp)
if(MPI_CXX_FOUND)
  list(APPEND GRASPCTL_MPI_SOURCES mpi_link.cpp dispatcher.cpp worker_rank.cpp rank0.cpp
    stop_signals.cpp mpi_campaign.cpp)
endif()
add_executable(graspctl-mpi ${GRASPCTL_MPI_SOURCES})
target_link_libraries(graspctl-mpi PRIVATE graspctl::cluster graspctl_options fmt::fmt
  Threads::Threads)
if(MPI_CXX_FOUND)
  target_link_libraries(graspctl-mpi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(graspctl-mpi PRIVATE GRASPCTL_HAVE_MPI=1)
else()
  target_compile_definitions(graspctl-mpi PRIVATE GRASPCTL_HAVE_MPI=0)
endif()
