#include "controller/grasp_controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "controller/errors.hpp"
#include "controller/kinematics.hpp"

namespace graspctl {
namespace {

// bound on d * cycle / m_u for the spring damping: beyond it a sampled loop with one cycle of
// delay rings instead of damping (see SpringNetwork::evaluate)
constexpr double kMaxDampingStep = 1.0;
// samples of the planned trajectories searched for the closest approach of adjacent fingers
constexpr int kTrajectorySamples = 50;
// adjacent planned fingertip centres closer than this are a broken plan [m]
constexpr double kMinSafeDistance = 1e-3;

const ControllerParams& validated(const ControllerParams& p) {
  p.validate();
  return p;
}

bool in_mask(std::uint32_t mask, int f) noexcept {
  return ((mask >> f) & 1u) != 0;
}

}  // namespace

const char* to_string(GraspPhase phase) noexcept {
  switch (phase) {
    case GraspPhase::kOpen:
      return "open";
    case GraspPhase::kClosing:
      return "closing";
    case GraspPhase::kGrasped:
      return "grasped";
    case GraspPhase::kReleased:
      return "released";
  }
  return "unknown";
}

const char* to_string(FingerMode mode) noexcept {
  switch (mode) {
    case FingerMode::kParked:
      return "parked";
    case FingerMode::kHoldOpen:
      return "hold_open";
    case FingerMode::kApproach:
      return "approach";
    case FingerMode::kDrawn:
      return "drawn";
    case FingerMode::kCompliant:
      return "compliant";
    case FingerMode::kMissed:
      return "missed";
    case FingerMode::kGrasp:
      return "grasp";
  }
  return "unknown";
}

const char* to_string(StepStatus status) noexcept {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kBadMeasurement:
      return "bad_measurement";
    case StepStatus::kClamped:
      return "clamped";
  }
  return "unknown";
}

GraspController::GraspController(const HandModel& model, const GraspPlan& plan, Strategy strategy,
                                 const ControllerParams& params)
    : model_(&model),
      plan_(plan),
      strategy_(strategy),
      params_(validated(params)),
      detector_(model.finger_count(), params.contact_threshold, params.contact_window,
                params.contact_debounce) {
  auto fail = [](const std::string& what) { throw ConfigError("grasp controller: " + what); };
  if (plan.finger_count != model.finger_count())
    fail(fmt::format("the plan is for a hand of {} fingers, the model has {}", plan.finger_count,
                     model.finger_count()));
  if (!model.has_form(plan.form_id))
    fail(fmt::format("the plan's form {} is not a form of hand {}", plan.form_id, model.name()));
  const FingerForm& form = model.form(plan.form_id);
  if (static_cast<int>(form.fingers.size()) != plan.form_size ||
      !std::equal(form.fingers.begin(), form.fingers.end(), plan.form.begin()))
    fail(fmt::format("the plan's fingers do not match form {} of hand {}", plan.form_id,
                     model.name()));
  for (int f = 0; f < plan.finger_count; ++f) {
    const FingerPlan& p = plan.fingers[static_cast<std::size_t>(f)];
    if (!p.q_open.allFinite() || !p.open_point.allFinite() || !p.grasp_point.allFinite())
      fail(fmt::format("the plan of finger {} is not finite",
                       model.fingers()[static_cast<std::size_t>(f)].name));
    if (p.in_form && !(p.trajectory_length > 1e-4))
      fail(fmt::format("the trajectory of finger {} is shorter than 0.1 mm",
                       model.fingers()[static_cast<std::size_t>(f)].name));
  }
  // eq. (15)-(17) with l_safe of each collision spring no larger than the closest its two
  // fingertips come along their planned trajectories (which all reach their grasp points
  // together, so at the same fraction s): the planned motion must be an equilibrium of the
  // whole network, as it is of the grasp springs (eq. 2, rest lengths the planned distances). A
  // plan that fans fingers closer than l_safe (four fingers round a 50 mm bottle) would otherwise
  // keep a collision spring pushing a finger off its line throughout the approach, held only by
  // the Cartesian impedance; at the first contact that impedance is released (rule 3) and the
  // spring throws the drawn finger sideways, round the object instead of onto it
  std::array<double, kMaxFingers> safe{};
  for (int k = 1; k + 1 < plan.form_size; ++k) {
    const int a = plan.form[static_cast<std::size_t>(k)];
    const int b = plan.form[static_cast<std::size_t>(k) + 1];
    double closest = params_.safe_distance;
    for (int i = 0; i <= kTrajectorySamples; ++i) {
      const double sf = static_cast<double>(i) / kTrajectorySamples;
      closest =
          std::min(closest, (plan.trajectory_point(a, sf) - plan.trajectory_point(b, sf)).norm());
    }
    if (!(closest > kMinSafeDistance))
      fail(
          fmt::format("the planned trajectories of fingers {} and {} come within {:.1f} mm of "
                      "each other",
                      model.fingers()[static_cast<std::size_t>(a)].name,
                      model.fingers()[static_cast<std::size_t>(b)].name, closest * 1e3));
    safe[static_cast<std::size_t>(k - 1)] = closest;
  }
  network_ = SpringNetwork(
      std::span<const int>(plan.form.data(), static_cast<std::size_t>(plan.form_size)),
      std::span<const double>(plan.rest_lengths.data(),
                              static_cast<std::size_t>(plan.form_size - 1)),
      params_, std::span<const double>(safe.data(), static_cast<std::size_t>(plan.form_size - 2)));
  form_mask_ =
      finger_mask(std::span<const int>(plan.form.data(), static_cast<std::size_t>(plan.form_size)));
  for (int f = 0; f < model.finger_count(); ++f) {
    const auto fs = static_cast<std::size_t>(f);
    const FingerPlan& p = plan.fingers[fs];
    mode_[fs] = in_mask(form_mask_, f) ? FingerMode::kHoldOpen : FingerMode::kParked;
    q_contact_[fs] = p.q_open;
    trajectory_end_[fs] = p.grasp_point + params_.squeeze_depth * p.closing_direction;
    if (in_mask(form_mask_, f)) longest_ = std::max(longest_, p.trajectory_length);
  }
  diag_.strategy = strategy;
  diag_.finger_count = model.finger_count();
  diag_.spring_count = network_.size();
}

void GraspController::start_closing(double t) noexcept {
  if (phase_ != GraspPhase::kOpen) return;
  phase_ = GraspPhase::kClosing;
  closing_time_ = t;
  // contacts felt while the arm moved do not count: the approach starts afresh
  detector_.reset();
  for (int f = 0; f < model_->finger_count(); ++f)
    if (in_mask(form_mask_, f)) mode_[static_cast<std::size_t>(f)] = FingerMode::kApproach;
}

void GraspController::release(double t) noexcept {
  phase_ = GraspPhase::kReleased;
  release_time_ = t;
  for (int f = 0; f < model_->finger_count(); ++f)
    if (in_mask(form_mask_, f)) mode_[static_cast<std::size_t>(f)] = FingerMode::kHoldOpen;
}

double GraspController::progress(double t) const noexcept {
  // the longest trajectory advances at closing_speed, the others proportionally, so that every
  // finger reaches its planned point at the same time
  if (phase_ == GraspPhase::kOpen) return 0.0;
  return std::max(0.0, params_.closing_speed * (t - closing_time_) / longest_);
}

bool GraspController::trajectory_ended(int f, double t) const noexcept {
  // a trajectory ends squeeze_depth past the planned surface point
  const FingerPlan& p = plan_.fingers[static_cast<std::size_t>(f)];
  const double s_end = (p.trajectory_length + params_.squeeze_depth) / p.trajectory_length;
  return progress(t) * longest_ / p.trajectory_length >= s_end;
}

bool GraspController::finger_decided(int f, double t) const noexcept {
  const auto fs = static_cast<std::size_t>(f);
  switch (mode_[fs]) {
    case FingerMode::kCompliant:
    case FingerMode::kGrasp:
    case FingerMode::kMissed:
      return true;
    case FingerMode::kApproach:
      // on its line: decided once it touches or its trajectory has ended without a contact
      return detector_.in_contact(f) || trajectory_ended(f, t);
    default:
      return false;
  }
}

void GraspController::update_modes(const HandState& s) noexcept {
  if (phase_ != GraspPhase::kClosing) return;
  int contacts = 0;
  bool any = false;
  bool trajectories_done = true;
  for (int k = 0; k < plan_.form_size; ++k) {
    const int f = plan_.form[static_cast<std::size_t>(k)];
    const auto fs = static_cast<std::size_t>(f);
    const bool touch = detector_.in_contact(f);
    contacts += touch ? 1 : 0;
    any = any || touch;
    // Section III: from the contact instant, q_d = q(t_c) and k_p = 0
    if (strategy_ == Strategy::kAdaptive && touch && mode_[fs] != FingerMode::kCompliant) {
      mode_[fs] = FingerMode::kCompliant;
      q_contact_[fs] = s.q.col(f);
    }
    if (!trajectory_ended(f, s.time)) trajectories_done = false;
  }
  if (strategy_ == Strategy::kAdaptive && any && std::isnan(drawn_time_)) {
    // the first contact: the grasp springs' rest lengths start from where the fingers are
    drawn_time_ = s.time;
    for (int i = 0; i < network_.size(); ++i) {
      const SpringSpec& sp = network_.spring(i);
      draw_start_[static_cast<std::size_t>(i)] =
          (kin_[static_cast<std::size_t>(sp.a)].tip - kin_[static_cast<std::size_t>(sp.b)].tip)
              .norm();
    }
  }
  if (strategy_ == Strategy::kAdaptive && any) {
    // the fingers still free leave their trajectories: the springs draw them to the object
    for (int k = 0; k < plan_.form_size; ++k) {
      const auto fs = static_cast<std::size_t>(plan_.form[static_cast<std::size_t>(k)]);
      if (mode_[fs] == FingerMode::kApproach) mode_[fs] = FingerMode::kDrawn;
    }
  }
  int missed = 0;
  if (strategy_ == Strategy::kAdaptive && any &&
      s.time - drawn_time_ >= params_.draw_timeout - 1e-9) {
    // a finger drawn this long without touching passes the object by (its line misses it): it
    // stops where it is and its springs let go, so that the grasp closes on the fingers that hold
    for (int k = 0; k < plan_.form_size; ++k) {
      const auto fs = static_cast<std::size_t>(plan_.form[static_cast<std::size_t>(k)]);
      if (mode_[fs] == FingerMode::kDrawn) {
        mode_[fs] = FingerMode::kMissed;
        q_contact_[fs] = s.q.col(static_cast<int>(fs));
      }
      if (mode_[fs] == FingerMode::kMissed) ++missed;
    }
  }
  const bool thumb_holds = detector_.in_contact(model_->thumb());
  const bool all = contacts == plan_.form_size || (missed > 0 && thumb_holds && contacts >= 2 &&
                                                   contacts + missed == plan_.form_size);
  if (all && (strategy_ == Strategy::kAdaptive || trajectories_done)) {
    phase_ = GraspPhase::kGrasped;
    grasp_time_ = s.time;
    for (int k = 0; k < plan_.form_size; ++k) {
      const auto fs = static_cast<std::size_t>(plan_.form[static_cast<std::size_t>(k)]);
      if (mode_[fs] == FingerMode::kMissed) continue;
      mode_[fs] = FingerMode::kGrasp;
      tip_grasped_[fs] = kin_[fs].tip;
    }
  }
}

CartesianGains GraspController::impedance_gains() const noexcept {
  return {params_.impedance_stiffness, params_.impedance_damping, params_.compliant_damping};
}

void GraspController::line_guide(int f, bool hold, Eigen::Vector3d& tau) const noexcept {
  if (params_.guide_stiffness <= 0.0) return;
  const auto fs = static_cast<std::size_t>(f);
  const FingerPlan& p = plan_.fingers[fs];
  add_line_guide(kin_[fs], p.open_point, p.closing_direction, hold ? &tip_grasped_[fs] : nullptr,
                 params_.guide_stiffness, params_.impedance_damping, tau);
}

void GraspController::approach_law(int f, double prog, const HandState& s,
                                   Eigen::Vector3d& tau) noexcept {
  // the desired point runs along the planned line and stops squeeze_depth past the surface
  const auto fs = static_cast<std::size_t>(f);
  const FingerPlan& p = plan_.fingers[fs];
  const double s_end = (p.trajectory_length + params_.squeeze_depth) / p.trajectory_length;
  const double s_f = prog * longest_ / p.trajectory_length;
  const bool moving = s_f < s_end;
  const Eigen::Vector3d x_d = moving ? plan_.trajectory_point(f, s_f) : trajectory_end_[fs];
  const Eigen::Vector3d v_d =
      moving ? Eigen::Vector3d(p.closing_direction *
                               (params_.closing_speed * p.trajectory_length / longest_))
             : Eigen::Vector3d::Zero();
  add_cartesian_impedance(kin_[fs], s.dq.col(f), x_d, v_d, impedance_gains(), tau);
  diag_.fingers[fs].tip_desired = x_d;
}

Eigen::Vector3d GraspController::finger_law(int f, double prog, const HandState& s,
                                            std::uint32_t& grasp_mask,
                                            std::uint32_t& collision_mask) noexcept {
  const auto fs = static_cast<std::size_t>(f);
  const FingerPlan& p = plan_.fingers[fs];
  FingerDiagnostics& d = diag_.fingers[fs];
  // g(theta) of eq. (1) and (11)
  Eigen::Vector3d tau = gravity_torque(model_->fingers()[fs], s.q.col(f), palm_g_);
  d.tip_desired = kin_[fs].tip;
  d.q_desired = s.q.col(f);
  switch (mode_[fs]) {
    case FingerMode::kParked:
    case FingerMode::kHoldOpen:
      add_joint_impedance(s.q.col(f), s.dq.col(f), p.q_open, params_.joint_stiffness,
                          params_.joint_damping, tau);
      d.q_desired = p.q_open;
      break;
    case FingerMode::kApproach:
      approach_law(f, prog, s, tau);
      collision_mask |= 1u << f;
      break;
    case FingerMode::kDrawn:
      // the paper's observation: uncertainties are taken up along the planned trajectories
      line_guide(f, false, tau);
      tau.noalias() -= params_.compliant_damping * s.dq.col(f);
      grasp_mask |= 1u << f;
      collision_mask |= 1u << f;
      break;
    case FingerMode::kMissed:
    case FingerMode::kCompliant:
      // k_p = 0: the desired posture q(t_c) is kept for the record; only damping acts
      add_joint_impedance(s.q.col(f), s.dq.col(f), q_contact_[fs], 0.0, params_.compliant_damping,
                          tau);
      d.q_desired = q_contact_[fs];
      break;
    case FingerMode::kGrasp:
      if (strategy_ == Strategy::kAdaptive) {
        line_guide(f, true, tau);
        tau.noalias() -= params_.compliant_damping * s.dq.col(f);
        grasp_mask |= 1u << f;
      } else {
        add_cartesian_impedance(kin_[fs], s.dq.col(f), trajectory_end_[fs], Eigen::Vector3d::Zero(),
                                impedance_gains(), tau);
        d.tip_desired = trajectory_end_[fs];
      }
      collision_mask |= 1u << f;
      break;
  }
  return tau;
}

void GraspController::advance_squeeze(double t) noexcept {
  // the ramp runs over squeeze_time, and holds while the last command asked any joint of the form
  // more than squeeze_torque_share of its limit: a saturated thumb pushes less than the fingers
  // it opposes, and the difference shoves the object (docs/controller.md, step 5)
  const double dt = std::isnan(squeeze_advanced_at_) ? 0.0 : t - squeeze_advanced_at_;
  squeeze_advanced_at_ = t;
  if (demand_share_ > params_.squeeze_torque_share) return;
  squeeze_progress_ = params_.squeeze_time > 0.0
                          ? std::min(1.0, squeeze_progress_ + dt / params_.squeeze_time)
                          : 1.0;
}

double GraspController::demand_share(const FingerMatrix& tau) const noexcept {
  double share = 0.0;
  for (int k = 0; k < plan_.form_size; ++k) {
    const int f = plan_.form[static_cast<std::size_t>(k)];
    const FingerModel& finger = model_->fingers()[static_cast<std::size_t>(f)];
    for (int j = 0; j < kDofPerFinger; ++j)
      share = std::max(share,
                       std::abs(tau(j, f)) / finger.joints[static_cast<std::size_t>(j)].max_torque);
  }
  return share;
}

double GraspController::grasp_rest_lengths(double t, std::uint32_t grasp_mask,
                                           std::array<double, kMaxSprings>& rest) const noexcept {
  // the planned distances while closing; once fingers are drawn, shrinking at drawing_speed from
  // the distances at the first contact to the planned ones minus the preload; minus the squeeze
  // ramp once every finger holds the object. Returns the offset they are heading for.
  double rest_offset = 0.0;
  const bool drawing = strategy_ == Strategy::kAdaptive && grasp_mask != 0;
  double squeezed = 0.0;
  if (drawing) {
    rest_offset = params_.contact_preload;
    if (phase_ == GraspPhase::kGrasped) {
      squeezed = params_.squeeze * squeeze_progress_;
      rest_offset += squeezed;
    }
  }
  for (int i = 0; i < network_.size(); ++i) {
    const auto is = static_cast<std::size_t>(i);
    double r = network_.spring(i).rest_length;
    if (drawing) {
      const double target = r - params_.contact_preload;
      r = target;
      if (params_.drawing_speed > 0.0 && draw_start_[is] > target)
        r = std::max(target, draw_start_[is] - params_.drawing_speed * (t - drawn_time_));
      r -= squeezed;
    }
    const SpringSpec& sp = network_.spring(i);
    if (mode_[static_cast<std::size_t>(sp.a)] == FingerMode::kMissed ||
        mode_[static_cast<std::size_t>(sp.b)] == FingerMode::kMissed)
      r = (kin_[static_cast<std::size_t>(sp.a)].tip - kin_[static_cast<std::size_t>(sp.b)].tip)
              .norm();
    rest[is] = r;
  }
  return rest_offset;
}

void GraspController::record_cycle(const TorqueCommand& out, int clamped) noexcept {
  diag_.phase = phase_;
  diag_.contacts = 0;
  diag_.undecided = 0;
  for (int f = 0; f < out.finger_count; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    FingerDiagnostics& d = diag_.fingers[fs];
    d.mode = mode_[fs];
    d.in_contact = detector_.in_contact(f);
    d.contact_time = detector_.contact_time(f);
    d.external_torque = detector_.external_torque().col(f);
    d.filtered_torque = detector_.filtered_torque().col(f);
    d.tip = kin_[fs].tip;
    d.command = out.tau.col(f);
    if (in_mask(form_mask_, f) && d.in_contact) ++diag_.contacts;
    if (in_mask(form_mask_, f) && phase_ == GraspPhase::kClosing && !finger_decided(f, diag_.time))
      ++diag_.undecided;
  }
  diag_.closing_time = closing_time_;
  diag_.grasp_time = grasp_time_;
  diag_.clamped = clamped;
}

StepStatus GraspController::step(const HandState& s, TorqueCommand& out) noexcept {
  const int n = model_->finger_count();
  out.time = s.time;
  out.sequence = s.sequence;
  out.finger_count = n;
  out.enabled = true;
  ++diag_.cycle;
  diag_.time = s.time;
  if (s.finger_count != n || !all_finite(s)) {
    // nothing can be computed from a broken measurement: command no torque at all
    out.tau.setZero();
    last_command_.setZero();
    diag_.phase = phase_;
    diag_.clamped = 0;
    return StepStatus::kBadMeasurement;
  }

  detector_.update(s.tau, last_command_, s.time);
  compute_hand_kinematics(*model_, s.q, s.dq, kin_);
  update_modes(s);

  // eq. (11): each finger's law and g(theta), then the springs' -dV/dtheta and damping, eq.
  // (13) and (16), added by the spring network
  if (phase_ == GraspPhase::kGrasped && strategy_ == Strategy::kAdaptive) advance_squeeze(s.time);
  const double prog = progress(s.time);
  FingerMatrix tau_c = FingerMatrix::Zero();
  std::uint32_t grasp_mask = 0;
  std::uint32_t collision_mask = 0;
  for (int f = 0; f < n; ++f)
    tau_c.col(f) = finger_law(f, prog, s, grasp_mask, collision_mask);
  std::array<double, kMaxSprings> rest{};
  diag_.rest_offset = grasp_rest_lengths(s.time, grasp_mask, rest);
  diag_.spring_energy =
      network_.evaluate(kin_, grasp_mask, collision_mask, rest, params_.cycle_period,
                        kMaxDampingStep, tau_c, diag_.springs);

  apply_torque_feedback(tau_c, detector_.external_torque(), params_.torque_feedback_gain, n,
                        out.tau);
  demand_share_ = demand_share(out.tau);
  const int clamped = clamp_to_limits(*model_, out);
  last_command_ = out.tau;
  record_cycle(out, clamped);
  return clamped > 0 ? StepStatus::kClamped : StepStatus::kOk;
}

}  // namespace graspctl
