#include "cluster/mpi_campaign.hpp"

#include <unistd.h>

#include <sstream>
#include <thread>

#include "cluster/data_fingerprint.hpp"
#include "cluster/mpi_link.hpp"
#include "cluster/rank0.hpp"
#include "cluster/rank_info.hpp"
#include "cluster/worker_rank.hpp"
#include "controller/hand_model.hpp"
#include "protocol/data_files.hpp"
#include "storage/runner_claims.hpp"

namespace graspctl::cluster {
namespace {

// a worker rank's part: its hello, then the trials it is sent
void run_worker(const MpiSession& session, MpiLink& link, const MpiRunOptions& options) {
  const int cores = usable_cores();
  const int jobs = rank_jobs(options.jobs, cores, std::thread::hardware_concurrency(),
                             session.ranks_on_this_node());
  const ProcessIdentity self = this_process();
  link.send(0, encode_hello({jobs, self.pid, data_fingerprint(data_dir()), cores, self.host}));
  run_worker_rank(link, jobs, [](const TrialSpec& spec, const std::atomic<bool>& stop) {
    TrialOptions trial;
    trial.stop = &stop;
    return run_trial(spec, trial);
  });
}

}  // namespace

int mpi_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  MpiSession session(argc, argv);
  // every rank reads the same command line; rank 0 alone says what is wrong with it
  std::ostringstream quiet;
  const bool first = session.rank() == 0;
  int status = 0;
  const std::optional<MpiRunOptions> options =
      parse_command_line(argc, argv, first ? out : quiet, first ? err : quiet, status);
  if (!options) return status;
  try {
    MpiLink link;
    if (first) return run_rank0(session, link, *options, out, err);
    run_worker(session, link, *options);
    return 0;
  } catch (const std::exception& e) {
    // a rank that cannot go on ends the job: what rank 0 stored stays, the next run resumes
    err << "graspctl-mpi: rank " << session.rank() << ": " << e.what()
        << "; ending the job (run the same command again to resume)\n"
        << std::flush;
    MPI_Abort(MPI_COMM_WORLD, first ? 2 : 1);
    return 1;
  }
}

}  // namespace graspctl::cluster
