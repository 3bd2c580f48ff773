#include "sim/trial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <system_error>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "sim/sim_backend.hpp"
#include "sim/trial_parameters.hpp"

namespace graspctl {
namespace {

using Clock = std::chrono::steady_clock;

// why a backend call failed, as a trial's failure reason: a simulation that blew up, or the
// name of the hand's fault
std::string fault_reason(const HandBackend& backend) {
  const FaultCode code = backend.fault().code;
  if (code == FaultCode::kNumerical || code == FaultCode::kNone) return "blow_up";
  return to_string(code);
}

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// minimum-jerk profile from 0 to 1 over u in [0, 1]
double smooth(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = a.translation() + s * (b.translation() - a.translation());
  t.linear() =
      Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return t;
}

// angle between the object's axis now and at the reference, both seen from the palm [rad]
double relative_tilt(const Eigen::Isometry3d& palm_T_object_ref,
                     const Eigen::Isometry3d& palm_T_object) {
  const Eigen::Vector3d a = palm_T_object_ref.linear().col(2);
  const Eigen::Vector3d b = palm_T_object.linear().col(2);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double world_tilt(const Eigen::Isometry3d& t) {
  return std::acos(std::clamp(t.linear()(2, 2), -1.0, 1.0));
}

// A trial can end before its script does once its outcome can no longer change: the object has
// lain still, touched by nothing, for kSettledTime, and the hand can no longer come to it. Either
// no posture of the fingers anywhere along the rest of the arm's path reaches it
// (Scene::hand_clearance > 0), or, once the lift has begun, the whole hand is above the object's
// highest point (Scene::height_above_object > kAboveObject): the arm only rises or holds from
// then on, and the controller, past its closing, only closes the fingers further, which lifts
// their lowest points towards the palm. The object will lie there to the end, and every metric
// that decides the outcome keeps its value.
constexpr double kSettledTime = 0.05;    // [s]
constexpr double kStillSpeed = 1e-3;     // [m/s]
constexpr double kStillRotation = 0.02;  // [rad/s]
constexpr double kAboveObject = 0.005;   // [m]

// counts how long the object has been left alone, at rest and out of the hand's reach
class SettledWatch {
 public:
  // out_of_reach(): whether the hand can no longer come to the object where it is now (asked
  // only while the object rests untouched)
  template <typename OutOfReach>
  bool decided(const sim::Scene& scene, OutOfReach out_of_reach, double dt) {
    const sim::StepLoad& load = scene.step_load();
    const bool alone = load.finger_object == 0 && load.palm_object == 0 &&
                       scene.object_velocity().norm() < kStillSpeed &&
                       scene.object_angular_velocity().norm() < kStillRotation && out_of_reach();
    settled_for_ = alone ? settled_for_ + dt : 0.0;
    return settled_for_ >= kSettledTime - 1e-9;
  }

 private:
  double settled_for_ = 0.0;
};

// what is left of the arm's path from the palm's position now [m]: the lift, from here (before
// it) or from where it began (during it); nothing in the hold
Eigen::Vector3d remaining_palm_path(TrialStage stage, const Eigen::Isometry3d& lift_from,
                                    const Eigen::Isometry3d& palm, const Eigen::Vector3d& lift) {
  if (stage == TrialStage::kHold) return Eigen::Vector3d::Zero();
  if (stage == TrialStage::kLift) return lift_from.translation() + lift - palm.translation();
  return lift;
}

// one trace row per cycle, in SI units
class Trace {
 public:
  Trace(const HandModel& hand, const GraspPlan& plan) : hand_(hand), plan_(plan) {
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

  void add(double t, TrialStage stage, const Diagnostics& d, const sim::Scene& scene) {
    const Eigen::Isometry3d obj = scene.object_pose();
    const Eigen::Vector3d palm = scene.palm_pose().translation();
    fmt::format_to(
        std::back_inserter(text_),
        "{:.4f},{},{},{:.6f},{:.6f},{:.6f},{:.3f},{:.6f},{:.6f},{:.6f},{:.6g}", t, to_string(stage),
        to_string(d.phase), obj.translation().x(), obj.translation().y(), obj.translation().z(),
        world_tilt(obj) * 180.0 / std::numbers::pi, palm.x(), palm.y(), palm.z(), d.spring_energy);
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

  const std::string& text() const { return text_; }

 private:
  const HandModel& hand_;
  const GraspPlan& plan_;
  std::string text_;
};

}  // namespace

TrialResult run_trial(const TrialSpec& spec, const TrialOptions& given) {
  const Clock::time_point wall_start = Clock::now();
  const HandModel& hand = given.hand != nullptr ? *given.hand : HandModel::default_model();
  const ObjectCatalogue& objects =
      given.objects != nullptr ? *given.objects : ObjectCatalogue::default_catalogue();

  // bad input is refused before anything runs
  const TrialPlan prepared = plan_trial(spec, hand, objects, &apply_controller_overrides);
  // the overrides of the world, the script and the object act on copies of their own; the grasp
  // is planned for the catalogue's object, the one the hand expects
  TrialOptions options = given;
  ObjectModel object = *prepared.object;
  apply_trial_parameters(spec.params, {nullptr, &options.physics, &options, &object});
  const ControllerParams& params = prepared.params;
  const GraspPlan& plan = prepared.plan;
  const ExpectedObject expected = expected_object(object);
  std::ofstream trace_file;
  std::filesystem::path trace_tmp;
  if (!options.trace_csv.empty()) {
    trace_tmp = options.trace_csv;
    trace_tmp += ".partial";
    trace_file.open(trace_tmp, std::ios::binary | std::ios::trunc);
    if (!trace_file)
      throw ConfigError(fmt::format("trace {}: cannot write the file", options.trace_csv.string()));
  }

  TrialResult result;
  result.spec = spec;
  TrialMetrics& m = result.metrics;

  // the seed: placement jitter, friction spread, sensor noise
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto clipped = [&](double sigma) { return sigma * std::clamp(normal(rng), -3.0, 3.0); };
  const double jitter_x = clipped(options.placement_jitter);
  const double jitter_y = clipped(options.placement_jitter);
  const double friction_scale = 1.0 + clipped(options.friction_spread);
  const double table_scale = 1.0 + clipped(options.friction_spread);
  const std::uint64_t noise_seed = rng();

  // the expected object's frame is the world frame; the object stands at offset + jitter
  const Eigen::Isometry3d world_T_pregrasp = plan.object_T_palm;
  const Eigen::Vector3d back = spec.approach == Approach::kTop
                                   ? Eigen::Vector3d(0, 0, 1)
                                   : Eigen::Vector3d(-world_T_pregrasp.linear().col(2));
  Eigen::Isometry3d world_T_start = world_T_pregrasp;
  world_T_start.translation() += options.approach_distance * back;

  sim::SceneSetup setup;
  setup.hand = &hand;
  setup.world_T_palm = world_T_start;
  setup.q_initial = plan.open_posture();
  setup.object = &object;
  setup.world_T_object =
      Eigen::Translation3d(spec.offset_x + jitter_x, spec.offset_y + jitter_y, 0) *
      Eigen::Isometry3d::Identity();
  setup.object_friction = object.friction * friction_scale;
  sim::PhysicsParams physics = options.physics;
  physics.table_friction *= table_scale;
  sim::Scene scene(setup, physics);
  sim::SimBackend simulated(scene, params.cycle_period,
                            sim::SensorParams{options.torque_noise, noise_seed});
  std::unique_ptr<HandBackend> link;
  if (options.hand_link) link = options.hand_link(simulated);
  HandBackend& backend = link != nullptr ? *link : static_cast<HandBackend&>(simulated);
  GraspController controller(hand, plan, spec.strategy, params);
  Trace* trace = nullptr;
  std::unique_ptr<Trace> trace_owner;
  if (trace_file.is_open()) {
    trace_owner = std::make_unique<Trace>(hand, plan);
    trace = trace_owner.get();
  }

  const double dt = simulated.cycle_period();
  const int steps = simulated.steps_per_cycle();
  const Eigen::Vector3d world_g(0, 0, -physics.gravity);
  const Eigen::Isometry3d object_start = scene.object_pose();

  HandState state;
  TorqueCommand command;
  TrialStage stage = TrialStage::kSettle;
  double t = 0.0;
  double stage_start = 0.0;
  double close_start = 0.0;
  double lift_start_z = 0.0;
  Eigen::Isometry3d palm_T_object_close = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d palm_T_object_hold = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d palm_T_object_lift = Eigen::Isometry3d::Identity();
  bool lifted = false;  // the lift began
  Eigen::Isometry3d lift_from = world_T_pregrasp;
  Eigen::Vector3d object_at_close = Eigen::Vector3d::Zero();
  double max_rise = 0.0;
  bool touched = false;
  std::array<double, kMaxFingers> force_sum{};
  int force_samples = 0;
  Clock::duration physics_time{};
  Clock::duration controller_time{};
  std::string error;
  SettledWatch settled;
  ClosingRest closing_rest(plan, options.closing_rest);
  bool decided = false;  // ended once the outcome could no longer change
  const Eigen::Vector3d lift_path(0, 0, options.lift_height);

  for (;;) {
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      error = "stopped";
      break;
    }
    // one control cycle: measure, control, command
    if (backend.read(state) != BackendStatus::kOk) {
      error = fault_reason(backend);
      break;
    }
    const Eigen::Isometry3d palm = scene.palm_pose();
    controller.set_gravity(palm.linear().transpose() * world_g);
    const Clock::time_point c0 = Clock::now();
    controller.step(state, command);
    controller_time += Clock::now() - c0;

    // the scripted arm: where the palm is at the end of this cycle
    const double t_next = t + dt;
    const double since = t_next - stage_start;
    Eigen::Isometry3d target = palm;
    switch (stage) {
      case TrialStage::kSettle:
        target = world_T_start;
        break;
      case TrialStage::kApproach:
        target =
            interpolate(world_T_start, world_T_pregrasp, smooth(since / options.approach_time));
        break;
      case TrialStage::kClose:
      case TrialStage::kSqueeze:
        target = world_T_pregrasp;
        break;
      case TrialStage::kLift: {
        Eigen::Isometry3d up = lift_from;
        up.translation().z() += options.lift_height;
        target = interpolate(lift_from, up, smooth(since / options.lift_time));
        break;
      }
      case TrialStage::kHold:
        target = palm;
        break;
    }
    // the palm's target is set before the command goes out: a linked hand may step at once
    scene.move_palm_to(target, steps);
    const Clock::time_point p0 = Clock::now();
    BackendStatus st = backend.write(command);
    if (st == BackendStatus::kOk) st = backend.wait_next_cycle();
    physics_time += Clock::now() - p0;
    if (st != BackendStatus::kOk) {
      error = fault_reason(backend);
      break;
    }
    t = t_next;

    // ground truth for the metrics
    const Eigen::Isometry3d obj = scene.object_pose();
    const Eigen::Isometry3d palm_now = scene.palm_pose();
    const auto& contacts = scene.finger_contacts();
    if (stage == TrialStage::kClose || stage == TrialStage::kSqueeze) {
      const double tc = t - close_start;
      for (int k = 0; k < plan.form_size; ++k) {
        const int f = plan.form[static_cast<std::size_t>(k)];
        const auto fi = static_cast<std::size_t>(f);
        if (contacts[fi].touching && std::isnan(m.contact_time[fi])) {
          m.contact_time[fi] = tc;
          if (m.first_contact_finger < 0) {
            m.first_contact_finger = f;
            m.first_contact_time = tc;
          }
        }
      }
      const Eigen::Vector3d d = scene.object_com() - object_at_close;
      m.approach_displacement = std::max(m.approach_displacement, std::hypot(d.x(), d.y()));
      m.approach_tilt = std::max(m.approach_tilt, world_tilt(obj));
    }
    for (const sim::FingerContact& c : contacts)
      touched = touched || c.touching;
    if (stage == TrialStage::kLift || stage == TrialStage::kHold)
      max_rise = std::max(max_rise, obj.translation().z() - lift_start_z);
    if (stage == TrialStage::kHold && t - stage_start > options.hold_time - 0.1) {
      for (int k = 0; k < plan.form_size; ++k) {
        const auto fi = static_cast<std::size_t>(plan.form[static_cast<std::size_t>(k)]);
        force_sum[fi] += contacts[fi].normal_force;
      }
      ++force_samples;
    }

    if (trace != nullptr) trace->add(t, stage, controller.diagnostics(), scene);
    if (options.observer) {
      TrialCycle cycle;
      cycle.time = t;
      cycle.stage = stage;
      cycle.state = &state;
      cycle.diagnostics = &controller.diagnostics();
      cycle.scene = &scene;
      options.observer(cycle);
    }

    // the script's stage changes
    const double in_stage = t - stage_start + 1e-9;
    // the lift starts from wherever the palm and the object are now
    const auto begin_lift = [&] {
      stage = TrialStage::kLift;
      stage_start = t;
      lift_from = palm_now;
      lift_start_z = obj.translation().z();
      palm_T_object_lift = palm_now.inverse() * obj;
      lifted = true;
    };
    bool done = false;
    switch (stage) {
      case TrialStage::kSettle:
        if (in_stage >= options.settle_time) {
          stage = TrialStage::kApproach;
          stage_start = t;
        }
        break;
      case TrialStage::kApproach:
        if (in_stage >= options.approach_time) {
          stage = TrialStage::kClose;
          stage_start = t;
          close_start = t;
          object_at_close = scene.object_com();
          palm_T_object_close = palm_now.inverse() * obj;
          controller.start_closing(state.time + dt);
        }
        break;
      case TrialStage::kClose:
        if (controller.phase() == GraspPhase::kGrasped) {
          stage = TrialStage::kSqueeze;
          stage_start = t;
        } else if (closing_rest.update(state, in_stage, dt) ||
                   in_stage >= options.closing_timeout) {
          begin_lift();
        }
        break;
      case TrialStage::kSqueeze:
        if (in_stage >= options.squeeze_wait) begin_lift();
        break;
      case TrialStage::kLift:
        if (in_stage >= options.lift_time) {
          stage = TrialStage::kHold;
          stage_start = t;
          palm_T_object_hold = palm_now.inverse() * obj;
        }
        break;
      case TrialStage::kHold:
        done = in_stage >= options.hold_time;
        break;
    }
    if (done) break;
    if (options.end_when_decided && stage >= TrialStage::kClose) {
      const Eigen::Vector3d path = remaining_palm_path(stage, lift_from, palm_now, lift_path);
      const bool lifting = stage == TrialStage::kLift || stage == TrialStage::kHold;
      const auto out_of_reach = [&] {
        return scene.hand_clearance(path) > 0.0 ||
               (lifting && scene.height_above_object() > kAboveObject);
      };
      if (settled.decided(scene, out_of_reach, dt)) {
        decided = true;
        break;
      }
    }
  }
  m.ended_when_decided = decided;

  // the outcome, from where the object ended up relative to the hand; a trial that ended once
  // decided is judged with the palm where the script would have taken it, around an object that
  // lies where it is: the lift would begin (or began) with it there, and the hold end so
  const Eigen::Isometry3d obj = scene.object_pose();
  Eigen::Isometry3d palm_end = scene.palm_pose();
  if (decided) {
    if (stage != TrialStage::kLift && stage != TrialStage::kHold) {
      lift_from = palm_end;
      palm_T_object_lift = palm_end.inverse() * obj;
      lifted = true;
    }
    if (stage != TrialStage::kHold) {
      palm_end = lift_from;
      palm_end.translation() += lift_path;
      palm_T_object_hold = palm_end.inverse() * obj;
    }
  }
  const Eigen::Isometry3d palm_T_object = palm_end.inverse() * obj;
  m.simulated_time = t;
  // counted by the simulated hand itself: a linked hand steps on its emulator's thread
  m.solver_messages = simulated.solver_messages();
  m.lift_height = obj.translation().z() - object_start.translation().z();
  m.hold_slip = (palm_T_object.translation() - palm_T_object_hold.translation()).norm();
  m.grasp_tilt = lifted ? relative_tilt(palm_T_object_close, palm_T_object_lift) : kNotSeen;
  m.final_tilt = relative_tilt(palm_T_object_close, palm_T_object);
  m.lift_rotation =
      Eigen::AngleAxisd(palm_T_object_lift.linear().transpose() * palm_T_object.linear()).angle();
  for (int k = 0; k < plan.form_size; ++k) {
    const auto fi = static_cast<std::size_t>(plan.form[static_cast<std::size_t>(k)]);
    m.grasp_force[fi] = force_samples > 0 ? force_sum[fi] / force_samples : 0.0;
  }
  int holding = 0;
  for (int k = 0; k < plan.form_size; ++k)
    holding +=
        scene.finger_contacts()[static_cast<std::size_t>(plan.form[static_cast<std::size_t>(k)])]
                .touching
            ? 1
            : 0;
  const bool thumb_holds = scene.finger_contacts()[static_cast<std::size_t>(hand.thumb())].touching;

  if (!error.empty()) {
    result.outcome = Outcome::kError;
    result.failure_reason = error;
  } else if (m.lift_height >= options.min_lift_fraction * options.lift_height && holding >= 2 &&
             thumb_holds) {
    // a grasp that caught the object tipped is not the planned grasp, even if the lift swings
    // the object back upright in the hand
    if (m.grasp_tilt > options.max_tilt || m.final_tilt > options.max_tilt) {
      result.outcome = Outcome::kFailure;
      result.failure_reason = "tilted";
    } else if (m.lift_rotation > options.max_lift_rotation) {
      result.outcome = Outcome::kFailure;
      result.failure_reason = "rotated_in_hand";
    } else if (m.hold_slip > options.max_hold_slip) {
      result.outcome = Outcome::kFailure;
      result.failure_reason = "slipping";
    } else {
      result.outcome = Outcome::kSuccess;
    }
  } else {
    result.outcome = Outcome::kFailure;
    if (!touched) {
      result.failure_reason = "missed";
    } else if (holding >= 1 && m.lift_height > 0.2 * options.lift_height) {
      result.failure_reason = "slid_out";
    } else if (max_rise > 0.2 * options.lift_height) {
      result.failure_reason = "dropped";
    } else if (world_tilt(obj) > 30.0 * std::numbers::pi / 180.0) {
      result.failure_reason = "tipped";
    } else if (m.approach_displacement > expected.radius) {
      result.failure_reason = "pushed_away";
    } else {
      result.failure_reason = "not_lifted";
    }
  }

  if (trace != nullptr) {
    trace_file << trace->text();
    trace_file.close();
    std::error_code ec;
    if (!trace_file || (std::filesystem::rename(trace_tmp, options.trace_csv, ec), ec)) {
      std::filesystem::remove(trace_tmp, ec);
      throw ConfigError(fmt::format("trace {}: cannot write the file", options.trace_csv.string()));
    }
  }
  result.timing.physics = seconds(physics_time);
  result.timing.controller = seconds(controller_time);
  result.timing.total = seconds(Clock::now() - wall_start);
  return result;
}

}  // namespace graspctl
