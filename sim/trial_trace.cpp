#include "sim/trial_trace.hpp"

#include <fmt/format.h>

#include <iterator>
#include <numbers>
#include <utility>

#include "controller/output_file.hpp"
#include "sim/trial_outcome.hpp"

namespace graspctl::sim {

TrialTrace::TrialTrace(const HandModel& hand, const GraspPlan& plan) : plan_(plan) {
  text_.reserve(1 << 20);
  text_ += "t_s,stage,phase,obj_x_m,obj_y_m,obj_z_m,obj_tilt_deg,palm_x_m,palm_y_m,palm_z_m,V_J";
  for (int k = 0; k < plan.form_size; ++k) {
    const std::string& n = hand.finger(plan.form[static_cast<std::size_t>(k)]).name;
    text_ += fmt::format(
        ",{0}_mode,{0}_contact,{0}_touch,{0}_tip_x_m,{0}_tip_y_m,{0}_tip_z_m,{0}_ext_abd_Nm,"
        "{0}_ext_base_Nm,{0}_ext_medial_Nm,{0}_cmd_abd_Nm,{0}_cmd_base_Nm,{0}_cmd_medial_Nm",
        n);
  }
  const int springs = 2 * plan.form_size - 3;
  for (int k = 0; k < springs; ++k) {
    text_ += fmt::format(
        ",spring{0}_kind,spring{0}_length_m,spring{0}_rest_m,spring{0}_force_N,"
        "spring{0}_damping_force_N",
        k);
  }
  text_ += "\n";
}

void TrialTrace::add(double t, TrialStage stage, const Diagnostics& d, const Scene& scene) {
  const Eigen::Isometry3d obj = scene.object_pose();
  const Eigen::Vector3d palm = scene.palm_pose().translation();
  fmt::format_to(std::back_inserter(text_),
                 "{:.4f},{},{},{:.6f},{:.6f},{:.6f},{:.3f},{:.6f},{:.6f},{:.6f},{:.6g}", t,
                 to_string(stage), to_string(d.phase), obj.translation().x(), obj.translation().y(),
                 obj.translation().z(), world_tilt(obj) * 180.0 / std::numbers::pi, palm.x(),
                 palm.y(), palm.z(), d.spring_energy);
  for (int k = 0; k < plan_.form_size; ++k) {
    const int f = plan_.form[static_cast<std::size_t>(k)];
    const FingerDiagnostics& fd = d.fingers[static_cast<std::size_t>(f)];
    fmt::format_to(std::back_inserter(text_),
                   ",{},{:d},{:d},{:.6f},{:.6f},{:.6f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f}",
                   to_string(fd.mode), fd.in_contact,
                   scene.finger_contacts()[static_cast<std::size_t>(f)].touching, fd.tip.x(),
                   fd.tip.y(), fd.tip.z(), fd.filtered_torque.x(), fd.filtered_torque.y(),
                   fd.filtered_torque.z(), fd.command.x(), fd.command.y(), fd.command.z());
  }
  for (int k = 0; k < d.spring_count; ++k) {
    const SpringReading& s = d.springs[static_cast<std::size_t>(k)];
    fmt::format_to(std::back_inserter(text_), ",{},{:.6f},{:.6f},{:.5f},{:.5f}",
                   k < plan_.form_size - 1 ? "grasp" : "collision", s.length, s.rest_length,
                   s.force, s.damping_force);
  }
  text_ += "\n";
}

TraceFile::TraceFile(std::filesystem::path path) : path_(std::move(path)) {
  require_output_path("trace", path_, OutputFormat::kCsv);
}

void TraceFile::commit(const std::string& text) const {
  write_output_file(path_, text, OutputFormat::kCsv);
}

}  // namespace graspctl::sim
