#include "sim/experiments.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "controller/controller_params.hpp"
#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/output_file.hpp"
#include "protocol/data_files.hpp"
#include "sim/sim_backend.hpp"

namespace graspctl::sim {
namespace {

// palm facing down, high above an empty table
Eigen::Isometry3d palm_high() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(0, 0, 0.35);
  return t;
}

// writes the experiment's trace, when a path is given (a regular file, whole or not at all)
void write_trace(const std::filesystem::path& path, const std::string& text) {
  if (!path.empty()) write_output_file(path, text, OutputFormat::kCsv);
}

// refuses a trace path before the experiment runs
void check_trace_path(const std::filesystem::path& path) {
  if (!path.empty()) require_output_path("trace", path, OutputFormat::kCsv);
}

// one experiment's world, controller and loop
struct Rig {
  const HandModel& hand = default_hand_model();
  ControllerParams params;
  GraspPlan plan;
  std::unique_ptr<Scene> scene;
  std::unique_ptr<SimBackend> backend;
  std::unique_ptr<GraspController> controller;
  HandState state;
  TorqueCommand command;

  Rig(const std::vector<std::pair<std::string, double>>& overrides, Strategy strategy,
      double rest_length) {
    for (const auto& [name, value] : overrides)
      params.set(name, value);
    params.validate();
    ExpectedObject expected;  // the glue stick, for the fingers' trajectories
    plan = plan_grasp(hand, 3, Approach::kTop, expected);
    if (rest_length > 0.0)
      for (int k = 0; k + 1 < plan.form_size; ++k)
        plan.rest_lengths[static_cast<std::size_t>(k)] = rest_length;
    SceneSetup setup;
    setup.hand = &hand;
    setup.world_T_palm = palm_high();
    setup.q_initial = plan.open_posture();
    scene = make_scene(setup);
    backend = std::make_unique<SimBackend>(*scene, params.cycle_period,
                                           SensorParams{kTorqueSensorNoise, 1});
    controller = std::make_unique<GraspController>(hand, plan, strategy, params);
  }

  // one control cycle; false on a blow-up
  bool cycle() {
    if (backend->read(state) != BackendStatus::kOk) return false;
    controller->set_gravity(scene->palm_pose().linear().transpose() * Eigen::Vector3d(0, 0, -9.81));
    controller->step(state, command);
    backend->write(command);
    scene->move_palm_to(palm_high(), backend->steps_per_cycle());
    return backend->wait_next_cycle() == BackendStatus::kOk;
  }
};

}  // namespace

double ExperimentSummary::figure(const std::string& name) const {
  for (const auto& [n, v] : figures)
    if (n == name) return v;
  throw std::out_of_range("no figure " + name);
}

ExperimentSummary run_springs_experiment(const std::filesystem::path& csv,
                                         const std::vector<std::pair<std::string, double>>& params,
                                         double rest_length, double push) {
  check_trace_path(csv);
  // no preload, no squeeze, no line guide: the springs alone pull the fingers to the rest length
  // itself, in all three directions (Fig. 3); no object either, so no finger gives up drawing
  std::vector<std::pair<std::string, double>> p = {
      {"contact_preload", 0.0}, {"squeeze", 0.0}, {"guide_stiffness", 0.0}, {"draw_timeout", 10.0}};
  p.insert(p.end(), params.begin(), params.end());
  Rig rig(p, Strategy::kAdaptive, rest_length);
  const int thumb = rig.hand.thumb();
  const double dt = rig.backend->cycle_period();
  // the operator pushes the thumb back, away from the fingers (palm -x)
  const Eigen::Vector3d push_dir = rig.scene->palm_pose().linear() * Eigen::Vector3d(-1, 0, 0);
  std::string text =
      "t_s,push_N,thumb_mode,d_thumb_index_m,d_thumb_middle_m,F_thumb_index_N,"
      "F_thumb_middle_N,D_thumb_index_N,D_thumb_middle_N,rest_m,V_J\n";
  const double t_close = 0.2, t_push = 0.3, push_time = 0.3, t_end = 3.0;
  double t = 0.0;
  bool closing = false;
  double contact_time = std::nan("");
  double peak_force = 0.0;
  double sum_a = 0.0, sum_b = 0.0;
  int n_tail = 0;
  bool ok = true;
  while (t < t_end - 1e-9) {
    if (!closing && t >= t_close) {
      rig.controller->start_closing(rig.state.time + dt);
      closing = true;
    }
    const bool pushing = t >= t_push && t < t_push + push_time;
    rig.scene->set_external_force(
        thumb, pushing ? Eigen::Vector3d(push * push_dir) : Eigen::Vector3d::Zero());
    if (!rig.cycle()) {
      ok = false;
      break;
    }
    t += dt;
    const Diagnostics& d = rig.controller->diagnostics();
    if (std::isnan(contact_time) && d.fingers[static_cast<std::size_t>(thumb)].in_contact)
      contact_time = t;
    const SpringReading& a = d.springs[0];
    const SpringReading& b = d.springs[1];
    peak_force = std::max({peak_force, std::abs(a.force), std::abs(b.force)});
    if (t > t_end - 0.2) {
      sum_a += a.length;
      sum_b += b.length;
      ++n_tail;
    }
    fmt::format_to(std::back_inserter(text),
                   "{:.4f},{:.2f},{},{:.6f},{:.6f},{:.5f},{:.5f},{:.5f},{:.5f},{:.4f},{:.6g}\n", t,
                   pushing ? push : 0.0, to_string(d.fingers[static_cast<std::size_t>(thumb)].mode),
                   a.length, b.length, a.force, b.force, a.damping_force, b.damping_force,
                   a.rest_length, d.spring_energy);
  }
  write_trace(csv, text);
  ExperimentSummary s;
  const double da = n_tail > 0 ? sum_a / n_tail : std::nan("");
  const double db = n_tail > 0 ? sum_b / n_tail : std::nan("");
  s.figures = {{"rest_length_m", rest_length},      {"thumb_contact_s", contact_time},
               {"final_thumb_index_m", da},         {"final_thumb_middle_m", db},
               {"peak_spring_force_N", peak_force}, {"blow_up", ok ? 0.0 : 1.0}};
  s.text = fmt::format(
      "springs (Fig. 3): thumb pushed with {:.1f} N at t = {:.2f} s, contact declared at {:.3f} s\n"
      "  thumb-index {:.1f} mm, thumb-middle {:.1f} mm after {:.1f} s (rest length {:.1f} mm)\n"
      "  peak spring force {:.2f} N{}\n",
      push, t_push, contact_time, da * 1e3, db * 1e3, t_end, rest_length * 1e3, peak_force,
      ok ? "" : "; the simulation blew up");
  return s;
}

ExperimentSummary run_collision_experiment(
    const std::filesystem::path& csv, const std::vector<std::pair<std::string, double>>& params,
    double push) {
  check_trace_path(csv);
  Rig rig(params, Strategy::kNonAdaptive, 0.0);
  const int index = rig.hand.finger_index("index");
  const int middle = rig.hand.finger_index("middle");
  const double dt = rig.backend->cycle_period();
  // the collision spring between index and middle is the last spring of form 3
  const int spring = rig.controller->springs().size() - 1;
  const double l_safe = rig.params.safe_distance;
  // push the middle fingertip towards the index fingertip
  std::string text = "t_s,push_N,d_index_middle_m,F_repel_N,D_repel_N,l_safe_m\n";
  const double t_push = 1.5, ramp = 1.0, hold = 0.5, t_end = 4.5;
  double t = 0.0;
  double min_distance = 1e9, peak_repel = 0.0, force_outside = 0.0;
  bool ok = true;
  rig.controller->start_closing(dt);
  while (t < t_end - 1e-9) {
    double f = 0.0;
    if (t >= t_push && t < t_push + ramp)
      f = push * (t - t_push) / ramp;
    else if (t >= t_push + ramp && t < t_push + ramp + hold)
      f = push;
    const Eigen::Vector3d dir =
        (rig.scene->fingertip(index) - rig.scene->fingertip(middle)).normalized();
    rig.scene->set_external_force(middle, f * dir);
    if (!rig.cycle()) {
      ok = false;
      break;
    }
    t += dt;
    const SpringReading& r =
        rig.controller->diagnostics().springs[static_cast<std::size_t>(spring)];
    min_distance = std::min(min_distance, r.length);
    peak_repel = std::max(peak_repel, r.force);
    if (r.length > l_safe) force_outside = std::max(force_outside, std::abs(r.force));
    fmt::format_to(std::back_inserter(text), "{:.4f},{:.3f},{:.6f},{:.5f},{:.5f},{:.3f}\n", t, f,
                   r.length, r.force, r.damping_force, l_safe);
  }
  write_trace(csv, text);
  ExperimentSummary s;
  s.figures = {{"safe_distance_m", l_safe},
               {"min_distance_m", min_distance},
               {"peak_repel_force_N", peak_repel},
               {"max_force_outside_safe_distance_N", force_outside},
               {"blow_up", ok ? 0.0 : 1.0}};
  s.text = fmt::format(
      "collision (Fig. 4): middle finger pushed towards the index with up to {:.1f} N\n"
      "  closest index-middle distance {:.1f} mm (l_safe {:.1f} mm), peak repelling force "
      "{:.2f} N\n"
      "  largest spring force while farther than l_safe: {:.3f} N{}\n",
      push, min_distance * 1e3, l_safe * 1e3, peak_repel, force_outside,
      ok ? "" : "; the simulation blew up");
  return s;
}

}  // namespace graspctl::sim
