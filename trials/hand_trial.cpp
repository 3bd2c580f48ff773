#include "trials/hand_trial.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <chrono>
#include <cmath>
#include <string_view>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/kinematics.hpp"
#include "drivers/can_hand_backend.hpp"
#include "protocol/control_cycle.hpp"
#include "protocol/metric_recorders.hpp"
#include "protocol/object_catalogue.hpp"
#include "protocol/trial_parameters.hpp"
#include "protocol/trial_script.hpp"

namespace graspctl {
namespace {

using Clock = ControlCycle::Clock;

constexpr double kGravity = 9.81;  // [m/s^2]

// what the operator's view calls each of the script's stages on a hand: the approach is the
// operator placing the object, the lift their test of the grasp, the hold the fingers' release
TrialStage shown_stage(TrialStage stage) noexcept {
  switch (stage) {
    case TrialStage::kApproach:
    case TrialStage::kHold:
      return TrialStage::kSettle;
    case TrialStage::kLift:
      return TrialStage::kHold;
    default:
      return stage;
  }
}

ScriptTimes script_times(const HandTrialOptions& o) {
  return {o.settle_time, o.closing_timeout, o.squeeze_wait, o.release_time};
}

// the force at a fingertip that explains the finger's external joint torques: tau_ext = J^T f,
// solved in the least-squares sense (fixed-size: no allocation) [N]
double fingertip_force(const HandModel& hand, int f, const HandState& s,
                       const Eigen::Vector3d& external_torque) noexcept {
  const Eigen::Matrix3d jt = fingertip_jacobian(hand, f, s.q.col(f)).transpose();
  const Eigen::Vector3d force = jt.colPivHouseholderQr().solve(external_torque);
  return std::isfinite(force.norm()) ? force.norm() : 0.0;
}

// bad input is refused before the hand moves, as run_trial refuses it; the grasp is planned for
// the object where it is expected, and the operator places it at the offset, so that the
// controller meets it where it really is, as in the simulation. The world, the script's
// simulated parts and the object are the real ones here: only the controller's parameters can
// be honoured.
TrialPlan prepare(const TrialSpec& spec, const HandModel& hand, const HandTrialOptions& options) {
  TrialPlan prepared = plan_trial(spec, hand, ObjectCatalogue::default_catalogue());
  if (const auto world = world_parameters(spec.params); !world.empty())
    throw ConfigError(fmt::format(
        "real-hand trial: {} cannot be honoured on a hand, which takes controller parameters only",
        fmt::join(world, ", ")));
  if (!(options.settle_time >= 0 && options.closing_timeout > 0 && options.squeeze_wait >= 0 &&
        options.release_time >= 0))
    throw ConfigError("real-hand trial: the script's times must be positive");
  return prepared;
}

// One trial on a hand: the script's stages with the operator's guide, and the hand's own
// metrics.
class HandTrial final : public ScriptedTrial {
 public:
  HandTrial(const TrialSpec& spec, HandBackend& backend, TrialGuide& guide,
            const HandTrialOptions& options)
      : spec_(spec),
        backend_(backend),
        guide_(guide),
        options_(options),
        hand_(backend.model()),
        prepared_(prepare(spec, hand_, options)),
        plan_(prepared_.plan),
        controller_(hand_, plan_, spec.strategy, prepared_.params),
        cycle_(backend, controller_),
        can_hand_(dynamic_cast<can::CanHandBackend*>(&backend)),
        dt_(backend.cycle_period()) {
    // the hand is held at the planned pre-grasp pose above a level table: gravity in the palm
    // frame is fixed by the plan
    controller_.set_gravity(plan_.object_T_palm.linear().transpose() *
                            Eigen::Vector3d(0, 0, -kGravity));
    result_.spec = spec;
    // nothing measures the object's pose on a real hand
    m_.approach_displacement = kNotSeen;
    m_.approach_tilt = kNotSeen;
    m_.lift_height = kNotSeen;
    m_.hold_slip = kNotSeen;
    m_.grasp_tilt = kNotSeen;
    m_.final_tilt = kNotSeen;
    m_.lift_rotation = kNotSeen;
    m_.solver_messages = 0;
    zero_.finger_count = hand_.finger_count();
  }

  TrialResult run(Clock::time_point wall_start) {
    script_.run(*this);
    finish();
    result_.timing = cycle_.timing(wall_start);
    return result_;
  }

  // one control cycle: measure, control, command; false when a fault or a stop ends the trial
  bool cycle() override {
    if (emergency_stopped()) return false;
    const auto clock = [&](const HandState& state) {
      if (!started_) {
        started_ = true;
        time_origin_ = state.time;
      }
    };
    if (!cycle_.run(clock, [] {})) return false;
    t_ = cycle_.state().time - time_origin_ + dt_;
    return true;
  }

  double time() const noexcept override { return t_; }

  void after_cycle() override {
    record_measurements();
    TrialCycle cycle;
    cycle.time = t_;
    cycle.stage = shown_stage(script_.stage());
    cycle.state = &cycle_.state();
    cycle.diagnostics = &controller_.diagnostics();
    guide_.on_cycle(cycle);
  }

  // after the verdict the fingers open
  void entered(TrialStage stage) override {
    if (stage == TrialStage::kHold) controller_.release(cycle_.state().time + dt_);
  }

  bool approached(double /*in_stage*/, bool& stop) override { return place(stop); }
  bool lifted(double /*in_stage*/) override { return judge(); }

 private:
  // the hand stops at once: its own emergency stop when it has one, else zero torque
  bool emergency_stopped() {
    if (options_.emergency_stop == nullptr ||
        !options_.emergency_stop->load(std::memory_order_relaxed))
      return false;
    if (can_hand_ != nullptr) {
      can_hand_->emergency_stop();
    } else {
      zero_.time = cycle_.state().time;
      backend_.write(zero_);
    }
    error_ = "emergency_stop";
    return true;
  }

  // what the hand itself measures: its contacts while closing, its forces while squeezing
  void record_measurements() {
    const Diagnostics& d = controller_.diagnostics();
    const TrialStage stage = script_.stage();
    if (stage == TrialStage::kClose || stage == TrialStage::kSqueeze) {
      for (int k = 0; k < plan_.form_size; ++k) {
        const int f = plan_.form[static_cast<std::size_t>(k)];
        const FingerDiagnostics& fd = d.fingers[static_cast<std::size_t>(f)];
        if (fd.in_contact) contacts_.touched(f, fd.contact_time);
      }
    }
    if (stage == TrialStage::kSqueeze && t_ - script_.start() >= 0.5 * options_.squeeze_wait)
      forces_.add(plan_, [&](int f) { return force_now(f); });
  }

  // the force the finger presses with now, from its joint torques [N]
  double force_now(int f) const noexcept {
    const Diagnostics& d = controller_.diagnostics();
    return fingertip_force(hand_, f, cycle_.state(),
                           d.fingers[static_cast<std::size_t>(f)].filtered_torque);
  }

  // the hand's own metrics: its contacts, timed from the start of the closing, and its grasp
  // forces, the squeeze's average, else (no squeeze) unmeasured
  template <typename Unmeasured>
  void write_hand_metrics(Unmeasured&& unmeasured) {
    m_.simulated_time = t_;
    for (int k = 0; k < plan_.form_size; ++k) {
      const int f = plan_.form[static_cast<std::size_t>(k)];
      m_.grasp_force[static_cast<std::size_t>(f)] =
          forces_.empty() ? unmeasured(f) : forces_.mean(f);
    }
    contacts_.write(m_, controller_.diagnostics().closing_time, true);
  }

  // the operator places the object and gives the go (true), or stops the trial (stop set)
  bool place(bool& stop) {
    if (!placed_announced_) {
      placed_announced_ = true;
      guide_.place(spec_);
    }
    const GuideAnswer a = guide_.placed();
    if (a == GuideAnswer::kStop) {
      error_ = "stopped";
      stop = true;
    }
    return a == GuideAnswer::kGo;
  }

  // the operator tests the grasp and judges it; true once they have
  bool judge() {
    if (!judged_announced_) {
      judged_announced_ = true;
      // after a closing that timed out, the forces the fingers press with now
      write_hand_metrics([&](int f) { return force_now(f); });
      guide_.judge(result_);
    }
    const GuideAnswer a = guide_.verdict(verdict_);
    if (a == GuideAnswer::kStop) error_ = "stopped";
    return a != GuideAnswer::kWait;
  }

  // the result: an error (a fault, a stop) or the operator's verdict
  void finish() {
    // judged: as the operator saw them; else (a fault, a stop) what was measured until then
    if (judged_announced_)
      m_.simulated_time = t_;
    else
      write_hand_metrics([](int) { return kNotSeen; });
    const std::string_view error = error_ != nullptr ? std::string_view(error_) : cycle_.fault();
    classify_outcome(result_, error, verdict_.outcome, verdict_.reason);
    if (!error.empty()) return;
    // the operator's verdict, which may itself be an error
    result_.note = verdict_.note;
    if (result_.outcome == Outcome::kSuccess)
      result_.manual_disturbance = verdict_.manual_disturbance;
    result_.judged_by = verdict_.operator_name.empty() ? "operator" : verdict_.operator_name;
  }

  const TrialSpec& spec_;
  HandBackend& backend_;
  TrialGuide& guide_;
  const HandTrialOptions& options_;
  const HandModel& hand_;
  const TrialPlan prepared_;
  const GraspPlan& plan_;
  GraspController controller_;
  ControlCycle cycle_;
  can::CanHandBackend* can_hand_;
  double dt_;

  TrialResult result_;
  TrialMetrics& m_ = result_.metrics;
  TorqueCommand zero_;
  TrialScript script_{cycle_, controller_, script_times(options_), dt_};
  double t_ = 0.0;
  bool started_ = false;
  double time_origin_ = 0.0;
  ContactTimes contacts_;  // as the controller detected them
  ForceAverage forces_;    // over the squeeze's second half
  bool placed_announced_ = false;
  bool judged_announced_ = false;
  Verdict verdict_;
  const char* error_ = nullptr;
};

}  // namespace

TrialResult run_hand_trial(const TrialSpec& spec, HandBackend& backend, TrialGuide& guide,
                           const HandTrialOptions& options) {
  if (spec.disturbance.kind != DisturbanceKind::kNone)
    throw ConfigError(fmt::format(
        "a hand cannot run the {} disturbance test: it is the simulation's (it pushes the "
        "simulated object); the operator judges a manual bump or pull in the verdict form",
        to_string(spec.disturbance.kind)));
  const Clock::time_point wall_start = Clock::now();
  return HandTrial(spec, backend, guide, options).run(wall_start);
}

}  // namespace graspctl
