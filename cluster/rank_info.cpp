#include "cluster/rank_info.hpp"

#include <algorithm>

namespace graspctl::cluster {

int rank_jobs(int jobs, unsigned cores, int ranks_on_node) noexcept {
  if (jobs > 0) return jobs;
  return std::max(1, static_cast<int>(cores) / std::max(1, ranks_on_node));
}

}  // namespace graspctl::cluster
