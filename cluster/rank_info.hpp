#pragma once
//! What rank 0 knows of every rank of an MPI campaign, and how many trials a rank runs at a time.

#include <cstdint>
#include <string>

namespace graspctl::cluster {

//! One rank as rank 0 knows it.
struct RankInfo {
  int rank = 0;
  std::string host;
  std::int64_t pid = 0;
  int jobs = 0;  //!< its trial threads (slots)
  int busy = 0;  //!< trials it runs now
  int done = 0;  //!< results it has returned in this run
};

//! A rank's trial threads: jobs when given (more than 0), else the node's cores shared among the
//! ranks on that node, at least one.
int rank_jobs(int jobs, unsigned cores, int ranks_on_node) noexcept;

}  // namespace graspctl::cluster
