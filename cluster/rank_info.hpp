#pragma once
//! What rank 0 knows of every rank of an MPI campaign, and how many trials a rank runs at a time.

#include <cstdint>
#include <string>
#include <vector>

namespace graspctl::cluster {

//! One rank as rank 0 knows it.
struct RankInfo {
  int rank = 0;
  std::string host;
  std::int64_t pid = 0;
  int jobs = 0;            //!< its trial threads (slots)
  std::uint64_t data = 0;  //!< its data files' fingerprint
  int cores = 0;           //!< the cores it may run on (its CPU affinity)
  int busy = 0;            //!< trials it runs now
  int done = 0;            //!< results it has returned in this run
};

//! A rank's trial threads: jobs when given (more than 0), else the node's cores shared among the
//! ranks on that node, but no more than the cores the rank may run on (mpirun binds ranks to
//! cores), at least one.
int rank_jobs(int jobs, int usable_cores, unsigned node_cores, int ranks_on_node) noexcept;

//! The cores this process may run on (sched_getaffinity), at least one.
int usable_cores() noexcept;

//! "0:12 1:15 2:14": each rank's trials of this run.
std::string per_rank_counts(const std::vector<RankInfo>& ranks);

//! A line for rank 0's terminal when a rank runs more trial threads than it has cores (mpirun
//! bound it to fewer), saying how to give it more; empty otherwise.
std::string binding_warning(const RankInfo& rank);

}  // namespace graspctl::cluster
