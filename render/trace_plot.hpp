#pragma once
//! The trace plot of one trial in the manner of the paper's Fig. 3 and Fig. 4: the inter-finger
//! distances (the springs' lengths, with their rest lengths), the spring forces and the damping
//! forces over time, as three stacked plots with real axes, labels and legends.

#include <filesystem>
#include <string>
#include <vector>

#include "controller/grasp_controller.hpp"
#include "controller/hand_model.hpp"
#include "controller/virtual_springs.hpp"
#include "render/image.hpp"

namespace graspctl::render {

//! One spring over time; every vector has one entry per sample of TraceData::time.
struct SpringTrace {
  std::string name;                   //!< "thumb-index", "index-middle", ...
  bool collision = false;             //!< a collision spring (eq. 15-17), else a grasp spring
  std::vector<double> length;         //!< inter-fingertip distance [m]
  std::vector<double> rest_length;    //!< rest length in effect (l_safe for a collision spring) [m]
  std::vector<double> force;          //!< eq. (4) / (17): -K (l - l_0) [N]
  std::vector<double> damping_force;  //!< -d dl/dt [N]
};

//! The springs of one trial, sampled over time.
struct TraceData {
  std::string title;         //!< e.g. "glue stick, 2 fingers, top, adaptive, offset (20, 0) mm"
  std::vector<double> time;  //!< sample times [s]
  std::vector<SpringTrace> springs;
};

//! Collects a trace from the controller's per-cycle diagnostics. Not for the control cycle
//! itself: record() appends to vectors (reserve() ahead to keep it cheap).
class TraceRecorder {
 public:
  //! Names every spring of the network after the hand model's fingers.
  TraceRecorder(const HandModel& model, const SpringNetwork& springs, std::string title);
  //! Reserves room for samples.
  void reserve(std::size_t samples);
  //! Appends one cycle's spring readings at d.time.
  void record(const Diagnostics& d) { record(d.time, d); }
  //! Appends one cycle's spring readings at time [s]; a time not after the last one is skipped.
  void record(double time, const Diagnostics& d);
  const TraceData& data() const noexcept { return data_; }

 private:
  TraceData data_;
};

//! Checks a trace: at least two samples, increasing finite times, at least one spring, every
//! spring's vectors as long as the time vector. Throws RenderError naming the spring and field.
void validate(const TraceData& trace);

//! Renders the trace plot as an image of width x height pixels (distances in mm, forces in N,
//! time in s).
Image render_trace_plot(const TraceData& trace, int width = 1200, int height = 1350);
//! Renders the trace plot and writes it as PNG (temporary file, then rename); the same as
//! write_trace_plot.
void render_trace_plot(const TraceData& trace, const std::filesystem::path& path, int width = 1200,
                       int height = 1350);
//! Renders the trace plot and writes it as PNG (temporary file, then rename).
void write_trace_plot(const TraceData& trace, const std::filesystem::path& path, int width = 1200,
                      int height = 1350);

}  // namespace graspctl::render
