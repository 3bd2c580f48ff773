#include "cluster/rank_info.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <algorithm>

namespace graspctl::cluster {

int rank_jobs(int jobs, int usable_cores, unsigned node_cores, int ranks_on_node) noexcept {
  if (jobs > 0) return jobs;
  const int share = static_cast<int>(node_cores) / std::max(1, ranks_on_node);
  return std::max(1, std::min(usable_cores, share));
}

int usable_cores() noexcept {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

std::string binding_warning(const RankInfo& rank) {
  if (rank.cores <= 0 || rank.jobs <= rank.cores) return {};
  return fmt::format(
      "rank {} runs {} trial threads on the {} core{} it is bound to, so they take turns: give "
      "mpirun --bind-to none, or --map-by ppr:1:node:PE={} (srun: --cpus-per-task={}), for a rank "
      "of several threads",
      rank.rank, rank.jobs, rank.cores, rank.cores == 1 ? "" : "s", rank.jobs, rank.jobs);
}

std::string per_rank_counts(const std::vector<RankInfo>& ranks) {
  std::string out;
  for (const RankInfo& r : ranks)
    out += fmt::format("{}{}:{}", out.empty() ? "" : " ", r.rank, r.done);
  return out;
}

}  // namespace graspctl::cluster
