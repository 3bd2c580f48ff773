#pragma once
//! The per-cycle trace of a simulated trial (`graspctl trial --trace`): one CSV row per control
//! cycle in SI units, written whole or not at all.

#include <filesystem>
#include <string>

#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/hand_model.hpp"
#include "protocol/trial_types.hpp"
#include "sim/scene.hpp"

namespace graspctl::sim {

//! The rows of one trial, kept in memory until the trial ends.
class TrialTrace {
 public:
  TrialTrace(const HandModel& hand, const GraspPlan& plan);
  //! One row: the script's stage, the object and the palm, then each finger of the form and
  //! each spring.
  void add(double t, TrialStage stage, const Diagnostics& d, const Scene& scene);
  const std::string& text() const noexcept { return text_; }

 private:
  const GraspPlan& plan_;
  std::string text_;
};

//! A trace file, checked when the trial starts and written whole once it ends
//! (write_output_file), so that an interrupted trial never leaves half a trace. A path that may
//! not take it is a ConfigError naming the file.
class TraceFile {
 public:
  //! Checks that path may take a CSV trace (throws ConfigError when not).
  explicit TraceFile(std::filesystem::path path);
  //! Writes text to the file (throws; the file is as it was on failure).
  void commit(const std::string& text) const;

 private:
  std::filesystem::path path_;
};

}  // namespace graspctl::sim
