#include "cluster/progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace graspctl::cluster {

std::string per_rank_counts(const std::vector<RankInfo>& ranks) {
  std::string out;
  for (const RankInfo& r : ranks)
    out += fmt::format("{}{}:{}", out.empty() ? "" : " ", r.rank, r.done);
  return out;
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const auto s = static_cast<long>(std::lround(seconds));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

void ClusterProgress::update(const RunProgress& p, const std::vector<RankInfo>& ranks) {
  const double fraction = p.planned > 0 ? static_cast<double>(p.done) / p.planned : 1.0;
  if (terminal_) {
    constexpr int kWidth = 24;
    const int filled = std::clamp(static_cast<int>(fraction * kWidth), 0, kWidth);
    err_ << fmt::format("\r[{}{}] {}/{} {:5.1f}%  {:.2f} trials/s  {} left  ranks {}  ",
                        std::string(filled, '#'), std::string(kWidth - filled, '.'), p.done,
                        p.planned, fraction * 100.0, p.rate, duration_text(p.remaining),
                        per_rank_counts(ranks))
         << std::flush;
    drawn_ = true;
    return;
  }
  const int step = static_cast<int>(fraction * 20.0);
  const bool last = p.done_this_run == p.pending_at_start;
  if (step > last_step_ || p.elapsed - last_time_ >= 10.0 || last) {
    last_step_ = step;
    last_time_ = p.elapsed;
    err_ << fmt::format(
                "progress: {}/{} trials ({:.1f}%), {:.2f} trials/s, {} left; trials per rank {}\n",
                p.done, p.planned, fraction * 100.0, p.rate, duration_text(p.remaining),
                per_rank_counts(ranks))
         << std::flush;
  }
}

void ClusterProgress::note(const std::string& line) {
  err_ << (drawn_ ? "\n" : "") << line << "\n" << std::flush;
  drawn_ = false;
}

void ClusterProgress::finish() {
  if (drawn_) err_ << "\n";
  drawn_ = false;
}

}  // namespace graspctl::cluster
