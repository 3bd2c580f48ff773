#pragma once
//! The progress of an MPI campaign on rank 0's terminal: the local runner's figures (trials
//! done, trials/s, time left) and how many trials each rank has run in this run. A bar redrawn in
//! place on a terminal; plain "progress:" lines (every 5% or 10 s) otherwise.

#include <ostream>
#include <string>
#include <vector>

#include "cluster/rank_info.hpp"
#include "trials/runner.hpp"

namespace graspctl::cluster {

//! "0:12 1:15 2:14": each rank's trials of this run.
std::string per_rank_counts(const std::vector<RankInfo>& ranks);
//! "1:05", "1:02:03", "?" for a time that is not known yet (NaN).
std::string duration_text(double seconds);

class ClusterProgress {
 public:
  ClusterProgress(std::ostream& err, bool terminal) : err_(err), terminal_(terminal) {}
  void update(const RunProgress& p, const std::vector<RankInfo>& ranks);
  //! A line of its own between the updates.
  void note(const std::string& line);
  //! Ends a bar drawn in place.
  void finish();

 private:
  std::ostream& err_;
  bool terminal_;
  bool drawn_ = false;
  int last_step_ = -1;
  double last_time_ = 0.0;
};

}  // namespace graspctl::cluster
