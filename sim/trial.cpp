#include "sim/trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "protocol/control_cycle.hpp"
#include "protocol/data_files.hpp"
#include "protocol/metric_recorders.hpp"
#include "protocol/trial_script.hpp"
#include "quality/grasp_quality.hpp"
#include "sim/disturbance.hpp"
#include "sim/sim_backend.hpp"
#include "sim/trial_outcome.hpp"
#include "sim/trial_parameters.hpp"
#include "sim/trial_trace.hpp"

namespace graspctl {
namespace {

using Clock = ControlCycle::Clock;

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

// What a trial runs with, checked, its overrides applied (bad input throws here). The overrides
// of the world, the script and the object act on copies of their own; the grasp is planned for
// the catalogue's object, the one the hand expects.
struct Prepared {
  const HandModel& hand;
  TrialPlan trial;
  TrialOptions options;
  ObjectModel object;
  double expected_radius = 0.0;   // of the object the hand expects [m]
  DisturbanceParams disturbance;  // the test after the hold
};

Prepared prepare(const TrialSpec& spec, const TrialOptions& given) {
  const HandModel& hand = given.hand != nullptr ? *given.hand : default_hand_model();
  const ObjectCatalogue& objects =
      given.objects != nullptr ? *given.objects : ObjectCatalogue::default_catalogue();
  Prepared p{hand,  plan_trial(spec, hand, objects, &apply_controller_overrides),
             given, {},
             0.0,   spec.disturbance};
  p.object = *p.trial.object;
  apply_trial_parameters(spec.params, {nullptr, &p.options.physics, &p.options, &p.object});
  p.expected_radius = expected_object(p.object).radius;
  return p;
}

// the seeded variability of one trial: placement jitter, friction spread, the sensors' noise
struct Variability {
  double jitter_x = 0.0;        // [m]
  double jitter_y = 0.0;        // [m]
  double friction_scale = 1.0;  // of the object's friction [-]
  double table_scale = 1.0;     // of the table's friction [-]
  std::uint64_t noise_seed = 0;
};

Variability draw_variability(std::uint64_t seed, const TrialOptions& options) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto clipped = [&](double sigma) { return sigma * std::clamp(normal(rng), -3.0, 3.0); };
  Variability v;
  v.jitter_x = clipped(options.placement_jitter);
  v.jitter_y = clipped(options.placement_jitter);
  v.friction_scale = 1.0 + clipped(options.friction_spread);
  v.table_scale = 1.0 + clipped(options.friction_spread);
  v.noise_seed = rng();
  return v;
}

// where the arm starts: approach_distance back from the pre-grasp pose (above it for a top
// grasp, behind it for a side grasp)
Eigen::Isometry3d start_pose(const TrialSpec& spec, const Eigen::Isometry3d& world_T_pregrasp,
                             double approach_distance) {
  const Eigen::Vector3d back = spec.approach == Approach::kTop
                                   ? Eigen::Vector3d(0, 0, 1)
                                   : Eigen::Vector3d(-world_T_pregrasp.linear().col(2));
  Eigen::Isometry3d world_T_start = world_T_pregrasp;
  world_T_start.translation() += approach_distance * back;
  return world_T_start;
}

// the expected object's frame is the world frame; the object stands at offset + jitter
sim::SceneSetup scene_setup(const TrialSpec& spec, const Prepared& p, const Variability& v,
                            const Eigen::Isometry3d& world_T_start) {
  sim::SceneSetup setup;
  setup.hand = &p.hand;
  setup.world_T_palm = world_T_start;
  setup.q_initial = p.trial.plan.open_posture();
  setup.object = &p.object;
  setup.world_T_object =
      Eigen::Translation3d(spec.offset_x + v.jitter_x, spec.offset_y + v.jitter_y, 0) *
      Eigen::Isometry3d::Identity();
  setup.object_friction = p.object.friction * v.friction_scale;
  return setup;
}

sim::PhysicsParams scene_physics(const Prepared& p, const Variability& v) {
  sim::PhysicsParams physics = p.options.physics;
  physics.table_friction *= v.table_scale;
  return physics;
}

ScriptTimes script_times(const TrialOptions& o) {
  return {o.settle_time, o.closing_timeout, o.squeeze_wait, o.hold_time};
}

// One simulated trial: the script's stages around the controller's cycles, the arm that moves
// through them, the ground truth recorded as it runs, and the verdict at the end.
class SimulatedTrial final : public ScriptedTrial {
 public:
  //! pull: the direction of a pull6 test to run after the hold (kPullDirections), -1: none
  SimulatedTrial(const TrialSpec& spec, const TrialOptions& given, int pull = -1)
      : pull_(pull),
        in_(prepare(spec, given)),
        o_(in_.options),
        plan_(in_.trial.plan),
        trace_file_(o_.trace_csv.empty() ? nullptr
                                         : std::make_unique<sim::TraceFile>(o_.trace_csv)),
        var_(draw_variability(spec.seed, o_)),
        world_T_pregrasp_(plan_.object_T_palm),
        world_T_start_(start_pose(spec, world_T_pregrasp_, o_.approach_distance)),
        physics_(scene_physics(in_, var_)),
        owned_scene_(
            sim::make_scene(scene_setup(spec, in_, var_, world_T_start_), physics_, spec.engine)),
        scene_(*owned_scene_),
        simulated_(scene_, in_.trial.params.cycle_period,
                   sim::SensorParams{o_.torque_noise, var_.noise_seed}),
        link_(o_.hand_link ? o_.hand_link(simulated_) : nullptr),
        backend_(link_ != nullptr ? *link_ : static_cast<HandBackend&>(simulated_)),
        controller_(in_.hand, plan_, spec.strategy, in_.trial.params),
        cycle_(backend_, controller_),
        trace_(trace_file_ != nullptr ? std::make_unique<sim::TrialTrace>(in_.hand, plan_)
                                      : nullptr),
        dt_(simulated_.cycle_period()),
        steps_(simulated_.steps_per_cycle()),
        world_g_(0, 0, -physics_.gravity),
        object_start_(scene_.object_pose()),
        lift_from_(world_T_pregrasp_),
        closing_rest_(plan_, {o_.rest_speed, o_.rest_duration, o_.rest_earliest}),
        lift_path_(0, 0, o_.lift_height) {
    result_.spec = spec;
  }

  TrialResult run(Clock::time_point wall_start) {
    decided_ = script_.run(*this);
    m_.ended_when_decided = decided_;
    judge();
    if (result_.outcome == Outcome::kSuccess) disturb();
    if (trace_ != nullptr) trace_file_->commit(trace_->text());
    result_.timing = cycle_.timing(wall_start);
    return result_;
  }

  // one control cycle: measure, control, move the arm, command; false when the trial ends here
  bool cycle() override {
    if (o_.stop != nullptr && o_.stop->load(std::memory_order_relaxed)) {
      error_ = "stopped";
      return false;
    }
    const double t_next = t_ + dt_;
    Eigen::Isometry3d palm;
    const auto gravity = [&](const HandState&) {
      palm = scene_.palm_pose();
      controller_.set_gravity(palm.linear().transpose() * world_g_);
    };
    // the palm's target is set before the command goes out: a linked hand may step at once
    const auto arm = [&] {
      scene_.move_palm_to(arm_target(palm, t_next - script_.start()), steps_);
    };
    if (!cycle_.run(gravity, arm)) {
      error_ = cycle_.fault();
      return false;
    }
    t_ = t_next;
    return true;
  }

  // the scripted arm: where the palm is at the end of this cycle, since seconds into the stage
  Eigen::Isometry3d arm_target(const Eigen::Isometry3d& palm, double since) const {
    switch (script_.stage()) {
      case TrialStage::kSettle:
        return world_T_start_;
      case TrialStage::kApproach:
        return interpolate(world_T_start_, world_T_pregrasp_, smooth(since / o_.approach_time));
      case TrialStage::kClose:
      case TrialStage::kSqueeze:
        return world_T_pregrasp_;
      case TrialStage::kLift: {
        Eigen::Isometry3d up = lift_from_;
        up.translation().z() += o_.lift_height;
        return interpolate(lift_from_, up, smooth(since / o_.lift_time));
      }
      case TrialStage::kHold:
        return palm;
    }
    return palm;
  }

  double time() const noexcept override { return t_; }

  void after_cycle() override {
    record_ground_truth();
    if (trace_ != nullptr) trace_->add(t_, script_.stage(), controller_.diagnostics(), scene_);
    observe();
  }

  // what the verdict compares against is taken as each stage begins
  void entered(TrialStage stage) override {
    if (stage == TrialStage::kClose) {
      close_start_ = t_;
      object_at_close_ = scene_.object_com();
      palm_T_object_close_ = scene_.palm_pose().inverse() * scene_.object_pose();
    } else if (stage == TrialStage::kLift) {
      begin_lift();
    } else if (stage == TrialStage::kHold) {
      palm_T_object_hold_ = scene_.palm_pose().inverse() * scene_.object_pose();
    }
  }

  bool approached(double in_stage, bool& /*stop*/) override { return in_stage >= o_.approach_time; }
  bool closing_at_rest(double in_stage) override {
    return closing_rest_.update(cycle_.state(), controller_.diagnostics(), in_stage, dt_);
  }
  bool lifted(double in_stage) override { return in_stage >= o_.lift_time; }
  bool decided() override { return decided_now(); }

 private:
  // ground truth for the metrics, after each cycle
  void record_ground_truth() {
    const Eigen::Isometry3d obj = scene_.object_pose();
    const auto& contacts = scene_.finger_contacts();
    const TrialStage stage = script_.stage();
    if (stage == TrialStage::kApproach && m_.approach_strike < 0) {
      // the approach-clearance rule: nothing but the pads touches the object on the way
      for (int f = 0; f < plan_.finger_count && m_.approach_strike < 0; ++f)
        if (contacts[static_cast<std::size_t>(f)].off_pad) m_.approach_strike = f;
      if (m_.approach_strike < 0 && scene_.step_load().palm_object > 0)
        m_.approach_strike = kPalmStrike;
    }
    if (stage >= TrialStage::kApproach && stage <= TrialStage::kSqueeze) {
      // a finger that meets the object while the hand still descends touches before the
      // closing: its time comes out negative (finish_metrics)
      for (int k = 0; k < plan_.form_size; ++k) {
        const int f = plan_.form[static_cast<std::size_t>(k)];
        if (contacts[static_cast<std::size_t>(f)].touching) contacts_.touched(f, t_);
      }
    }
    if (stage == TrialStage::kClose || stage == TrialStage::kSqueeze) {
      const Eigen::Vector3d d = scene_.object_com() - object_at_close_;
      m_.approach_displacement = std::max(m_.approach_displacement, std::hypot(d.x(), d.y()));
      m_.approach_tilt = std::max(m_.approach_tilt, sim::world_tilt(obj));
    }
    for (const sim::FingerContact& c : contacts)
      touched_ = touched_ || c.touching;
    if (stage == TrialStage::kLift || stage == TrialStage::kHold)
      max_rise_ = std::max(max_rise_, obj.translation().z() - lift_start_z_);
    if (stage == TrialStage::kHold && t_ - script_.start() > o_.hold_time - 0.1)
      forces_.add(plan_, [&](int f) { return contacts[static_cast<std::size_t>(f)].normal_force; });
  }

  void observe() {
    if (!o_.observer) return;
    TrialCycle cycle;
    cycle.time = t_;
    cycle.stage = script_.stage();
    cycle.state = &cycle_.state();
    cycle.diagnostics = &controller_.diagnostics();
    cycle.scene = &scene_;
    o_.observer(cycle);
  }

  // the lift starts from wherever the palm and the object are now
  void begin_lift() {
    const Eigen::Isometry3d palm = scene_.palm_pose();
    lift_from_ = palm;
    lift_start_z_ = scene_.object_pose().translation().z();
    palm_T_object_lift_ = palm.inverse() * scene_.object_pose();
    lifted_ = true;
  }

  // the outcome can no longer change (see SettledWatch)
  bool decided_now() {
    const TrialStage stage = script_.stage();
    if (!o_.end_when_decided || stage < TrialStage::kClose) return false;
    const Eigen::Vector3d path =
        remaining_palm_path(stage, lift_from_, scene_.palm_pose(), lift_path_);
    const bool lifting = stage == TrialStage::kLift || stage == TrialStage::kHold;
    const auto out_of_reach = [&] {
      return scene_.hand_clearance(path) > 0.0 ||
             (lifting && scene_.height_above_object() > kAboveObject);
    };
    return settled_.decided(scene_, out_of_reach, dt_);
  }

  // the outcome, from where the object ended up relative to the hand; a trial that ended once
  // decided is judged with the palm where the script would have taken it, around an object that
  // lies where it is: the lift would begin (or began) with it there, and the hold end so
  void judge() {
    const Eigen::Isometry3d obj = scene_.object_pose();
    Eigen::Isometry3d palm_end = scene_.palm_pose();
    if (decided_) {
      if (script_.stage() != TrialStage::kLift && script_.stage() != TrialStage::kHold) {
        lift_from_ = palm_end;
        palm_T_object_lift_ = palm_end.inverse() * obj;
        lifted_ = true;
      }
      if (script_.stage() != TrialStage::kHold) {
        palm_end = lift_from_;
        palm_end.translation() += lift_path_;
        palm_T_object_hold_ = palm_end.inverse() * obj;
      }
    }
    finish_metrics(obj, palm_end.inverse() * obj);
    if (o_.grasp_quality && error_.empty()) measure_quality();
    const char* failure = sim::stability_failure(m_, final_state(obj), o_);
    classify_outcome(result_, error_, *failure == '\0' ? Outcome::kSuccess : Outcome::kFailure,
                     failure);
  }

  void finish_metrics(const Eigen::Isometry3d& obj, const Eigen::Isometry3d& palm_T_object) {
    m_.simulated_time = t_;
    // counted by the simulated hand itself: a linked hand steps on its emulator's thread
    m_.solver_messages = simulated_.solver_messages();
    m_.lift_height = obj.translation().z() - object_start_.translation().z();
    m_.hold_slip = (palm_T_object.translation() - palm_T_object_hold_.translation()).norm();
    m_.grasp_tilt =
        lifted_ ? sim::relative_tilt(palm_T_object_close_, palm_T_object_lift_) : kNotSeen;
    m_.final_tilt = sim::relative_tilt(palm_T_object_close_, palm_T_object);
    m_.lift_rotation =
        Eigen::AngleAxisd(palm_T_object_lift_.linear().transpose() * palm_T_object.linear())
            .angle();
    for (int k = 0; k < plan_.form_size; ++k) {
      const int f = plan_.form[static_cast<std::size_t>(k)];
      m_.grasp_force[static_cast<std::size_t>(f)] = forces_.empty() ? 0.0 : forces_.mean(f);
    }
    // from the start of the closing (TrialMetrics), once it began
    contacts_.write(m_, close_start_, script_.stage() >= TrialStage::kClose);
  }

  // the quality of what the fingers hold now, torques scaled by the object's bounding radius
  void measure_quality() {
    std::vector<quality::Contact> contacts;
    for (const sim::ObjectContact& c : scene_.object_contacts())
      contacts.push_back({c.point, c.normal, c.friction, c.torsion});
    quality::QualityParams params;
    params.torque_scale = scene_.object_bound();
    const quality::GraspQuality q = quality::grasp_quality(contacts, scene_.object_com(), params);
    m_.grasp_epsilon = q.epsilon;
    m_.grasp_volume = q.volume;
    m_.grasp_contacts = static_cast<int>(contacts.size());
  }

  // the disturbance test after a successful hold: this trial's pull, or the bump; the outcome
  // and the other metrics are already set
  void disturb() {
    const DisturbanceParams& d = in_.disturbance;
    const double weight = in_.object.mass * physics_.gravity;
    if (d.kind == DisturbanceKind::kPull6 && pull_ >= 0) {
      sim::PullTest test(pull_direction(pull_), d.weights() * weight, d.ramp_or_push(),
                         d.move_threshold, com_in_palm());
      // a pull that a stop or a fault cut short has no result
      if (run_disturbance([&](double since) { return test.force(since); },
                          [&](double since) { return test.update(since, com_in_palm()); })) {
        m_.pull_held_force[static_cast<std::size_t>(pull_)] = test.held_force();
        m_.pull_moved[static_cast<std::size_t>(pull_)] = test.moved() ? 1 : 0;
      }
    } else if (d.kind == DisturbanceKind::kBump) {
      const Eigen::Isometry3d before = scene_.palm_pose().inverse() * scene_.object_pose();
      sim::BumpTest test(d.weights() * weight, d.ramp_or_push(), d.recover_time,
                         in_.expected_radius);
      if (run_disturbance([&](double since) { return test.force(since); },
                          [&](double since) { return test.over(since); }, test.point()))
        m_.bump_recovered = sim::BumpTest::recovered(bump_state(before), o_.max_tilt) ? 1 : 0;
    }
  }

  // cycles with the arm still and force(since) on the object until over(since) after a cycle;
  // false when a cycle failed (a fault, a stop)
  template <typename Force, typename Over>
  bool run_disturbance(Force force, Over over, const Eigen::Vector3d& from_com = {0, 0, 0}) {
    for (double since = 0.0;; since += dt_) {
      scene_.set_object_force(force(since), from_com);
      const bool ok = cycle();
      scene_.set_object_force(Eigen::Vector3d::Zero());
      if (!ok) return false;
      after_cycle();
      if (over(since)) return true;
    }
  }

  Eigen::Vector3d com_in_palm() const { return scene_.palm_pose().inverse() * scene_.object_com(); }

  sim::BumpState bump_state(const Eigen::Isometry3d& palm_T_object_before) const {
    const sim::FinalState end = final_state(scene_.object_pose());
    sim::BumpState s;
    s.thumb_holds = end.thumb_holds;
    s.fingers_holding = end.holding - (end.thumb_holds ? 1 : 0);
    s.on_table = scene_.object_on_table();
    s.tilt = sim::relative_tilt(palm_T_object_before,
                                scene_.palm_pose().inverse() * scene_.object_pose());
    s.speed = scene_.object_velocity().norm();
    return s;
  }

  sim::FinalState final_state(const Eigen::Isometry3d& obj) const {
    sim::FinalState end;
    end.touched = touched_;
    const auto& contacts = scene_.finger_contacts();
    for (int k = 0; k < plan_.form_size; ++k)
      end.holding +=
          contacts[static_cast<std::size_t>(plan_.form[static_cast<std::size_t>(k)])].touching ? 1
                                                                                               : 0;
    end.thumb_holds = contacts[static_cast<std::size_t>(in_.hand.thumb())].touching;
    end.max_rise = max_rise_;
    end.tilt = sim::world_tilt(obj);
    end.expected_radius = in_.expected_radius;
    return end;
  }

  int pull_;
  Prepared in_;
  const TrialOptions& o_;
  const GraspPlan& plan_;
  std::unique_ptr<sim::TraceFile> trace_file_;
  Variability var_;
  Eigen::Isometry3d world_T_pregrasp_;
  Eigen::Isometry3d world_T_start_;
  sim::PhysicsParams physics_;
  std::unique_ptr<sim::Scene> owned_scene_;
  sim::Scene& scene_;
  sim::SimBackend simulated_;
  std::unique_ptr<HandBackend> link_;
  HandBackend& backend_;
  GraspController controller_;
  ControlCycle cycle_;
  std::unique_ptr<sim::TrialTrace> trace_;
  double dt_;
  int steps_;
  Eigen::Vector3d world_g_;
  Eigen::Isometry3d object_start_;

  TrialResult result_;
  TrialMetrics& m_ = result_.metrics;
  TrialScript script_{cycle_, controller_, script_times(o_), dt_};
  double t_ = 0.0;
  double close_start_ = 0.0;
  double lift_start_z_ = 0.0;
  Eigen::Isometry3d palm_T_object_close_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d palm_T_object_hold_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d palm_T_object_lift_ = Eigen::Isometry3d::Identity();
  bool lifted_ = false;  // the lift began
  Eigen::Isometry3d lift_from_;
  Eigen::Vector3d object_at_close_ = Eigen::Vector3d::Zero();
  double max_rise_ = 0.0;
  bool touched_ = false;
  ContactTimes contacts_;  // when each finger of the form first touched, from the approach on
  ForceAverage forces_;    // over the hold's last 0.1 s
  std::string error_;
  SettledWatch settled_;
  ClosingRest closing_rest_;
  bool decided_ = false;  // ended once the outcome could no longer change
  Eigen::Vector3d lift_path_;
};

}  // namespace

TrialResult run_trial(const TrialSpec& spec, const TrialOptions& given) {
  spec.disturbance.validate();
  const Clock::time_point wall_start = Clock::now();
  TrialResult result = SimulatedTrial(spec, given).run(wall_start);
  if (spec.disturbance.kind != DisturbanceKind::kPull6 || result.outcome != Outcome::kSuccess)
    return result;
  // each direction from the held state: the same trial again, deterministic to the last digit,
  // then its pull; without the outputs of the trial itself
  TrialOptions again = given;
  again.trace_csv.clear();
  again.observer = nullptr;
  again.grasp_quality = false;
  for (int k = 0; k < static_cast<int>(kPullDirections.size()); ++k) {
    const TrialResult pulled = SimulatedTrial(spec, again, k).run(Clock::now());
    const auto i = static_cast<std::size_t>(k);
    result.metrics.pull_held_force[i] = pulled.metrics.pull_held_force[i];
    result.metrics.pull_moved[i] = pulled.metrics.pull_moved[i];
    result.timing.physics += pulled.timing.physics;
    result.timing.controller += pulled.timing.controller;
  }
  result.timing.total = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return result;
}

}  // namespace graspctl
