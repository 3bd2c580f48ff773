#pragma once
//! What `graspctl trial --snapshot FILE [--at SECONDS | --at PHASE]` and `--plot FILE` need from
//! a simulated trial: an observer for TrialOptions::observer that keeps the snapshot of the world
//! at the asked moment and the springs' trace, and the writing of both pictures afterwards.

#include <memory>
#include <optional>
#include <string>

#include "render/snapshot.hpp"
#include "render/trace_plot.hpp"
#include "sim/trial.hpp"

namespace graspctl {

class TrialPictures {
 public:
  //! snapshot_path or plot_path may be empty (that picture is not made). at: empty (the end of
  //! the trial), a time in seconds from the start ("1.5"), or a phase ("settle", "approach",
  //! "close", "squeeze", "lift", "hold": its first cycle). Throws ConfigError for a malformed at
  //! or an unknown phase, and the planner's ConfigError for a spec it cannot plan.
  TrialPictures(const TrialSpec& spec, std::string snapshot_path, const std::string& at,
                std::string plot_path);

  //! Call after every cycle (from TrialOptions::observer).
  void observe(const TrialCycle& cycle);
  //! Writes the pictures asked for; throws graspctl::Error (RenderError) when one cannot be
  //! written, or when the trial never reached the asked moment.
  void write() const;
  //! The snapshot kept so far, if any.
  const std::optional<render::Scene>& scene() const noexcept { return scene_; }

 private:
  std::string snapshot_path_;
  std::string plot_path_;
  std::optional<double> at_time_;
  std::optional<TrialStage> at_stage_;
  std::string caption_;
  std::optional<render::Scene> scene_;
  std::unique_ptr<render::TraceRecorder> trace_;
};

}  // namespace graspctl
