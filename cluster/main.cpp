// graspctl-mpi: one campaign across the ranks of an MPI job (docs/cluster.md). A build without
// MPI has the same command line and refuses to run.
#include <csignal>
#include <iostream>

#include "cluster/mpi_campaign.hpp"

int main(int argc, char** argv) {
  // a write beyond a file-size limit fails with a clear error instead of killing the process
  std::signal(SIGXFSZ, SIG_IGN);
#if GRASPCTL_HAVE_MPI
  return graspctl::cluster::mpi_main(argc, argv, std::cout, std::cerr);
#else
  int status = 0;
  if (!graspctl::cluster::parse_command_line(argc, argv, std::cout, std::cerr, status))
    return status;
  std::cerr << "graspctl-mpi: this graspctl was built without MPI: Open MPI was not found when it "
               "was configured; install libopenmpi-dev and openmpi-bin and configure again, or run "
               "the campaign on one machine with graspctl campaign run\n";
  return 2;
#endif
}
