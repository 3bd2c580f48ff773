#include "trials/hand_trial.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <chrono>
#include <cmath>

#include "controller/controller_params.hpp"
#include "controller/errors.hpp"
#include "controller/grasp_controller.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/kinematics.hpp"
#include "drivers/can_hand_backend.hpp"
#include "protocol/object_catalogue.hpp"
#include "protocol/trial_parameters.hpp"

namespace graspctl {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kGravity = 9.81;  // [m/s^2]

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// where the trial is in its script
enum class Step : std::uint8_t { kSettle, kPlace, kClose, kSqueeze, kJudge, kRelease };

TrialStage stage_of(Step step) noexcept {
  switch (step) {
    case Step::kSettle:
    case Step::kPlace:
    case Step::kRelease:
      return TrialStage::kSettle;
    case Step::kClose:
      return TrialStage::kClose;
    case Step::kSqueeze:
      return TrialStage::kSqueeze;
    case Step::kJudge:
      return TrialStage::kHold;
  }
  return TrialStage::kSettle;
}

// the force at a fingertip that explains the finger's external joint torques: tau_ext = J^T f,
// solved in the least-squares sense (fixed-size: no allocation) [N]
double fingertip_force(const HandModel& hand, int f, const HandState& s,
                       const Eigen::Vector3d& external_torque) noexcept {
  const Eigen::Matrix3d jt = fingertip_jacobian(hand, f, s.q.col(f)).transpose();
  const Eigen::Vector3d force = jt.colPivHouseholderQr().solve(external_torque);
  return std::isfinite(force.norm()) ? force.norm() : 0.0;
}

}  // namespace

TrialResult run_hand_trial(const TrialSpec& spec, HandBackend& backend, TrialGuide& guide,
                           const HandTrialOptions& options) {
  const Clock::time_point wall_start = Clock::now();
  const HandModel& hand = backend.model();

  // bad input is refused before the hand moves, as run_trial refuses it; the grasp is planned
  // for the object where it is expected, and the operator places it at the offset, so that the
  // controller meets it where it really is, as in the simulation
  const TrialPlan prepared = plan_trial(spec, hand, ObjectCatalogue::default_catalogue());
  // the world, the script's simulated parts and the object are the real ones here: only the
  // controller's parameters can be honoured
  if (const auto world = world_parameters(spec.params); !world.empty())
    throw ConfigError(fmt::format(
        "real-hand trial: {} cannot be honoured on a hand, which takes controller parameters only",
        fmt::join(world, ", ")));
  const ControllerParams& params = prepared.params;
  const GraspPlan& plan = prepared.plan;
  if (!(options.settle_time >= 0 && options.closing_timeout > 0 && options.squeeze_wait >= 0 &&
        options.release_time >= 0))
    throw ConfigError("real-hand trial: the script's times must be positive");
  GraspController controller(hand, plan, spec.strategy, params);
  // the hand is held at the planned pre-grasp pose above a level table: gravity in the palm
  // frame is fixed by the plan
  controller.set_gravity(plan.object_T_palm.linear().transpose() *
                         Eigen::Vector3d(0, 0, -kGravity));

  TrialResult result;
  result.spec = spec;
  TrialMetrics& m = result.metrics;
  // nothing measures the object's pose on a real hand
  m.approach_displacement = kNotSeen;
  m.approach_tilt = kNotSeen;
  m.lift_height = kNotSeen;
  m.hold_slip = kNotSeen;
  m.grasp_tilt = kNotSeen;
  m.final_tilt = kNotSeen;
  m.lift_rotation = kNotSeen;
  m.solver_messages = 0;

  auto* can_hand = dynamic_cast<can::CanHandBackend*>(&backend);
  const double dt = backend.cycle_period();
  HandState state;
  TorqueCommand command;
  TorqueCommand zero;
  zero.finger_count = hand.finger_count();
  Step step = Step::kSettle;
  double step_start = 0.0;
  double t = 0.0;
  bool started = false;
  double time_origin = 0.0;
  std::array<double, kMaxFingers> force_sum{};
  int force_samples = 0;
  bool placed_announced = false;
  bool judged_announced = false;
  Verdict verdict;
  Clock::duration controller_time{};
  Clock::duration hand_time{};
  const char* error = nullptr;
  std::string fault_name;

  for (;;) {
    if (options.emergency_stop != nullptr &&
        options.emergency_stop->load(std::memory_order_relaxed)) {
      // the hand stops at once: its own emergency stop when it has one, else zero torque
      if (can_hand != nullptr) {
        can_hand->emergency_stop();
      } else {
        zero.time = state.time;
        backend.write(zero);
      }
      error = "emergency_stop";
      break;
    }
    // one control cycle: measure, control, command
    if (backend.read(state) != BackendStatus::kOk) {
      fault_name = to_string(backend.fault().code);
      break;
    }
    if (!started) {
      started = true;
      time_origin = state.time;
    }
    const Clock::time_point c0 = Clock::now();
    controller.step(state, command);
    controller_time += Clock::now() - c0;
    const Clock::time_point h0 = Clock::now();
    BackendStatus st = backend.write(command);
    if (st == BackendStatus::kOk) st = backend.wait_next_cycle();
    hand_time += Clock::now() - h0;
    if (st != BackendStatus::kOk) {
      fault_name = to_string(backend.fault().code);
      if (backend.fault().code == FaultCode::kNone) fault_name = to_string(st);
      break;
    }
    t = state.time - time_origin + dt;
    const Diagnostics& d = controller.diagnostics();

    // what the hand itself measures: its contacts while closing, its forces while squeezing
    if (step == Step::kClose || step == Step::kSqueeze) {
      for (int k = 0; k < plan.form_size; ++k) {
        const int f = plan.form[static_cast<std::size_t>(k)];
        const auto fi = static_cast<std::size_t>(f);
        const FingerDiagnostics& fd = d.fingers[fi];
        if (fd.in_contact && std::isnan(m.contact_time[fi])) {
          m.contact_time[fi] = fd.contact_time - d.closing_time;
          if (m.first_contact_finger < 0 || m.contact_time[fi] < m.first_contact_time) {
            m.first_contact_finger = f;
            m.first_contact_time = m.contact_time[fi];
          }
        }
      }
    }
    if (step == Step::kSqueeze && t - step_start >= 0.5 * options.squeeze_wait) {
      for (int k = 0; k < plan.form_size; ++k) {
        const int f = plan.form[static_cast<std::size_t>(k)];
        force_sum[static_cast<std::size_t>(f)] +=
            fingertip_force(hand, f, state, d.fingers[static_cast<std::size_t>(f)].filtered_torque);
      }
      ++force_samples;
    }

    TrialCycle cycle;
    cycle.time = t;
    cycle.stage = stage_of(step);
    cycle.state = &state;
    cycle.diagnostics = &d;
    guide.on_cycle(cycle);

    // the script's steps
    const double in_step = t - step_start + 1e-9;
    bool done = false;
    switch (step) {
      case Step::kSettle:
        if (in_step >= options.settle_time) {
          step = Step::kPlace;
          step_start = t;
        }
        break;
      case Step::kPlace: {
        if (!placed_announced) {
          placed_announced = true;
          guide.place(spec);
        }
        const GuideAnswer a = guide.placed();
        if (a == GuideAnswer::kStop) {
          error = "stopped";
          done = true;
        } else if (a == GuideAnswer::kGo) {
          step = Step::kClose;
          step_start = t;
          controller.start_closing(state.time + dt);
        }
        break;
      }
      case Step::kClose:
        if (controller.phase() == GraspPhase::kGrasped) {
          step = Step::kSqueeze;
          step_start = t;
        } else if (in_step >= options.closing_timeout) {
          // the fingers hold anyway: the operator judges what they got
          step = Step::kJudge;
          step_start = t;
        }
        break;
      case Step::kSqueeze:
        if (in_step >= options.squeeze_wait) {
          step = Step::kJudge;
          step_start = t;
        }
        break;
      case Step::kJudge: {
        if (!judged_announced) {
          judged_announced = true;
          // the squeeze's average; after a closing that timed out, what the fingers press now
          for (int k = 0; k < plan.form_size; ++k) {
            const int f = plan.form[static_cast<std::size_t>(k)];
            const auto fi = static_cast<std::size_t>(f);
            m.grasp_force[fi] =
                force_samples > 0 ? force_sum[fi] / force_samples
                                  : fingertip_force(hand, f, state, d.fingers[fi].filtered_torque);
          }
          m.simulated_time = t;
          guide.judge(result);
        }
        const GuideAnswer a = guide.verdict(verdict);
        if (a == GuideAnswer::kStop) {
          error = "stopped";
        }
        if (a != GuideAnswer::kWait) {
          step = Step::kRelease;
          step_start = t;
          controller.release(state.time + dt);
        }
        break;
      }
      case Step::kRelease:
        done = in_step >= options.release_time;
        break;
    }
    if (done) break;
  }

  m.simulated_time = t;
  if (!judged_announced) {
    for (int k = 0; k < plan.form_size; ++k) {
      const auto fi = static_cast<std::size_t>(plan.form[static_cast<std::size_t>(k)]);
      m.grasp_force[fi] = force_samples > 0 ? force_sum[fi] / force_samples : kNotSeen;
    }
  }
  if (error != nullptr || !fault_name.empty()) {
    result.outcome = Outcome::kError;
    result.failure_reason = error != nullptr ? std::string(error) : fault_name;
  } else {
    result.outcome = verdict.outcome;
    result.failure_reason = verdict.outcome == Outcome::kSuccess ? "" : verdict.reason;
    result.note = verdict.note;
    result.judged_by = verdict.operator_name.empty() ? "operator" : verdict.operator_name;
  }
  result.timing.physics = seconds(hand_time);
  result.timing.controller = seconds(controller_time);
  result.timing.total = seconds(Clock::now() - wall_start);
  return result;
}

}  // namespace graspctl
