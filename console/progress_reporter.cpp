#include "console/progress_reporter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace graspctl {

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const auto s = static_cast<long>(std::lround(seconds));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

void ProgressReporter::update(const RunProgress& p, const std::string& detail) {
  const double fraction = p.planned > 0 ? static_cast<double>(p.done) / p.planned : 1.0;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = std::clamp(static_cast<int>(fraction * kWidth), 0, kWidth);
    err_ << fmt::format("\r[{}{}] {}/{} {:5.1f}%  {:.2f} trials/s  {} left  {}{}",
                        std::string(filled, '#'), std::string(kWidth - filled, '.'), p.done,
                        p.planned, fraction * 100.0, p.rate, duration_text(p.remaining), detail,
                        detail.empty() ? "" : "  ")
         << std::flush;
    drawn_ = true;
    return;
  }
  const int step = static_cast<int>(fraction * 20.0);
  const bool last = p.done_this_run == p.pending_at_start;
  if (step > last_step_ || p.elapsed - last_time_ >= 10.0 || last) {
    last_step_ = step;
    last_time_ = p.elapsed;
    err_ << fmt::format("progress: {}/{} trials ({:.1f}%), {:.2f} trials/s, {} left{}{}\n", p.done,
                        p.planned, fraction * 100.0, p.rate, duration_text(p.remaining),
                        detail.empty() ? "" : "; ", detail)
         << std::flush;
  }
}

void ProgressReporter::note(const std::string& line) {
  err_ << (drawn_ ? "\n" : "") << line << "\n" << std::flush;
  drawn_ = false;
}

void ProgressReporter::finish() {
  if (drawn_) err_ << "\n";
  drawn_ = false;
}

}  // namespace graspctl
