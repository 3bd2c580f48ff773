// How many trials a rank runs at a time, and the warning for a rank bound to fewer cores than
// it runs threads.
#include "cluster/rank_info.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "console/progress_reporter.hpp"

namespace graspctl::cluster {
namespace {

TEST(RankJobs, GivenJobsAreKept) {
  EXPECT_EQ(rank_jobs(8, 1, 2, 3), 8);
}

TEST(RankJobs, TheDefaultSharesTheNodeAndKeepsToTheRanksCores) {
  EXPECT_EQ(rank_jobs(0, 16, 16, 1), 16);  // one rank on the node: every core
  EXPECT_EQ(rank_jobs(0, 16, 16, 4), 4);   // four unbound ranks: a quarter each
  EXPECT_EQ(rank_jobs(0, 1, 16, 1), 1);    // bound to one core by mpirun
  EXPECT_EQ(rank_jobs(0, 2, 2, 3), 1);     // more ranks than cores: one each
}

TEST(RankJobs, ARankWithMoreThreadsThanCoresIsWarnedAbout) {
  RankInfo r;
  r.rank = 1;
  r.jobs = 4;
  r.cores = 1;
  const std::string w = binding_warning(r);
  EXPECT_NE(w.find("rank 1 runs 4 trial threads on the 1 core"), std::string::npos) << w;
  EXPECT_NE(w.find("--bind-to none"), std::string::npos) << w;
  r.cores = 4;
  EXPECT_EQ(binding_warning(r), "");
}

TEST(Progress, CountsPerRankAndDurations) {
  std::vector<RankInfo> ranks(3);
  for (int i = 0; i < 3; ++i) {
    ranks[static_cast<std::size_t>(i)].rank = i;
    ranks[static_cast<std::size_t>(i)].done = 10 + i;
  }
  EXPECT_EQ(per_rank_counts(ranks), "0:10 1:11 2:12");
  EXPECT_EQ(duration_text(65.0), "1:05");
  EXPECT_EQ(duration_text(3723.0), "1:02:03");
  EXPECT_EQ(duration_text(std::nan("")), "?");

  // rank 0's progress line is the local runner's with the counts at its end
  std::ostringstream err;
  ProgressReporter progress(err, false);
  RunProgress p;
  p.planned = 40;
  p.done = p.done_this_run = p.pending_at_start = 33;
  p.rate = 2.0;
  p.remaining = 3.5;
  progress.update(p, "trials per rank " + per_rank_counts(ranks));
  EXPECT_EQ(err.str(),
            "progress: 33/40 trials (82.5%), 2.00 trials/s, 0:04 left; trials per rank 0:10 1:11 "
            "2:12\n");
}

}  // namespace
}  // namespace graspctl::cluster
