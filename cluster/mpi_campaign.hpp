#pragma once
//! One campaign run by every rank of an MPI job (docs/cluster.md): rank 0 alone opens the trial
//! database, stores the plan (or finds it stored) and runs the campaign through the local
//! runner (trials/runner.hpp), registered as its runner, with a trial function that hands the
//! trials to the ranks' threads (cluster/dispatcher.hpp); every other rank runs the trials it is
//! sent (cluster/worker_rank.hpp).

#include <optional>
#include <ostream>
#include <string>

namespace graspctl::cluster {

//! The command line of graspctl-mpi.
struct MpiRunOptions {
  std::string file;     //!< a campaign file, or
  std::string preset;   //!< a shipped campaign
  std::string db;       //!< --db as given (empty: $GRASPCTL_DB, else graspctl.db)
  int jobs = 0;         //!< trial threads per rank; 0: the node's cores shared by its ranks
  int rank0_jobs = -1;  //!< rank 0's trial threads; -1: as every rank
  bool new_revision = false;
};

//! Reads the command line. nullopt when the program ends here: --help or --version (status 0,
//! written on out), or a mistake (status 2, said on err).
std::optional<MpiRunOptions> parse_command_line(int argc, const char* const* argv,
                                                std::ostream& out, std::ostream& err, int& status);

//! The whole of graspctl-mpi on one rank: starts MPI, reads the command line (rank 0 reports its
//! mistakes), runs this rank's part. Returns this rank's exit status: 0 when the campaign is done
//! (and on every rank but 0), 130 when a signal stopped it, 2 for bad input (the command line, the
//! campaign, a real-hand backend, the database), 1 for a failure at run time. Rank 0 reports on
//! err and writes the final line on out; another rank says nothing unless it fails, and then
//! ends the whole job (MPI_Abort), which the next run resumes.
int mpi_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace graspctl::cluster
