#pragma once
//! The approach-to-grasp controller: one state machine per grasp with a state per finger, on one
//! joint-torque based impedance controller, for both strategies.
//!
//! Phases: kOpen (the fingers hold their open or parked postures while the arm moves), kClosing
//! (from start_closing(): the form's fingers approach along their planned trajectories), kGrasped
//! (every finger of the form is in contact; the grasp squeezes and the arm may lift), kReleased
//! (from release(): every finger returns to its open posture). Adaptive strategy: a finger whose
//! contact is declared goes compliant (Section III), and from the first contact on the grasp and
//! collision springs (eq. 2-9, 15-17) draw the untouched fingers towards it; non-adaptive: every
//! finger keeps its Cartesian impedance to its planned trajectory through any contact. The rule
//! for which fingers the springs act on, and why, is in docs/controller.md, "The strategies".
//!
//! Every command is tau = K_tau tau_c + (1 - K_tau) tau_j (eq. 14, 18), with tau_c the
//! controller's torque including gravity compensation and tau_j = tau_c - tau_ext; commands are
//! clamped to the joint torque limits.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

#include "controller/contact_detector.hpp"
#include "controller/controller_params.hpp"
#include "controller/dynamics.hpp"
#include "controller/grasp_plan.hpp"
#include "controller/grasp_types.hpp"
#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"
#include "controller/impedance.hpp"
#include "controller/virtual_springs.hpp"

namespace graspctl {

//! Phase of the whole grasp.
enum class GraspPhase : std::uint8_t { kOpen = 0, kClosing = 1, kGrasped = 2, kReleased = 3 };

//! What one finger is doing.
enum class FingerMode : std::uint8_t {
  kParked = 0,     //!< not in the form: holds its parked posture by joint impedance
  kHoldOpen = 1,   //!< holds its open posture by joint impedance (kOpen, kReleased)
  kApproach = 2,   //!< Cartesian impedance along its planned trajectory
  kDrawn = 3,      //!< adaptive, after the first contact: driven by the springs only
  kCompliant = 4,  //!< in contact: q_d = q(t_c), k_p = 0 (gravity compensation and damping)
  kGrasp = 5,      //!< every finger in contact: the springs squeeze (adaptive) or the impedance
                   //!< presses (non-adaptive)
  kMissed = 6,     //!< adaptive: drawn for draw_timeout without touching; holds still, no spring
};

//! Result of one control cycle. The command written is always finite.
enum class StepStatus : std::uint8_t {
  kOk = 0,
  kBadMeasurement = 1,  //!< the state was not finite or had the wrong finger count: zero torque
  kClamped = 2,         //!< at least one torque was clamped to its limit
};

//! "open", "closing", "grasped", "released".
const char* to_string(GraspPhase phase) noexcept;
//! "parked", "hold_open", "approach", "drawn", "compliant", "grasp".
const char* to_string(FingerMode mode) noexcept;
//! "ok", "bad_measurement", "clamped".
const char* to_string(StepStatus status) noexcept;

//! One finger's share of a cycle's diagnostics.
struct FingerDiagnostics {
  FingerMode mode = FingerMode::kParked;
  bool in_contact = false;
  double contact_time = std::numeric_limits<double>::quiet_NaN();  //!< declared at [s]
  Eigen::Vector3d external_torque = Eigen::Vector3d::Zero();       //!< raw tau_meas - tau_cmd [Nm]
  Eigen::Vector3d filtered_torque = Eigen::Vector3d::Zero();       //!< the detector's average [Nm]
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();          //!< fingertip centre, palm frame [m]
  Eigen::Vector3d tip_desired = Eigen::Vector3d::Zero();  //!< desired point (kApproach) [m]
  Eigen::Vector3d q_desired = Eigen::Vector3d::Zero();    //!< desired joints (joint impedance,
                                                          //!< or q(t_c) when compliant) [rad]
  Eigen::Vector3d command = Eigen::Vector3d::Zero();      //!< torque commanded [Nm]
};

//! Everything one cycle did, fixed size.
struct Diagnostics {
  double time = 0.0;        //!< time of the measurement [s]
  std::uint32_t cycle = 0;  //!< cycles since construction
  GraspPhase phase = GraspPhase::kOpen;
  Strategy strategy = Strategy::kAdaptive;
  int finger_count = 0;
  std::array<FingerDiagnostics, kMaxFingers> fingers{};
  int contacts = 0;  //!< fingers of the form in contact
  //! fingers of the form that have neither made their contact nor given up: drawn by the springs
  //! within their draw_timeout, or still short of their trajectory's end (a trial script lifts
  //! only once this is 0)
  int undecided = 0;
  int spring_count = 0;        //!< 2n - 3
  SpringReadings springs{};    //!< every spring's endpoints, length, forces
  double spring_energy = 0.0;  //!< V, eq. (12) plus eq. (15) [J]
  //! how far below the planned distances the grasp rest lengths are heading (preload plus the
  //! squeeze ramp); each spring's rest length in effect is in springs [m]
  double rest_offset = 0.0;
  double closing_time = std::numeric_limits<double>::quiet_NaN();  //!< start_closing() at [s]
  double grasp_time = std::numeric_limits<double>::quiet_NaN();    //!< kGrasped at [s]
  int clamped = 0;                                                 //!< torques clamped this cycle
};

//! The grasp controller for one grasp. Built at set-up (throws), stepped every cycle (never
//! throws, never allocates).
class GraspController {
 public:
  //! Checks that the plan fits the model, validates params (ConfigError naming the parameter) and
  //! sizes every buffer. The model must outlive the controller; plan and params are copied.
  GraspController(const HandModel& model, const GraspPlan& plan, Strategy strategy,
                  const ControllerParams& params);

  //! One control cycle: reads the measured state, writes joint torque commands [Nm] to out.
  StepStatus step(const HandState& measured, TorqueCommand& out) noexcept;

  //! Gravity expressed in the palm frame [m/s^2]; compensated from the next cycle on. Default:
  //! zero (set it every cycle while the palm turns).
  void set_gravity(const Eigen::Vector3d& palm_g) noexcept { palm_g_ = palm_g; }
  //! Starts closing along the planned trajectories at time t [s] (kOpen -> kClosing).
  void start_closing(double t) noexcept;
  //! Opens the hand: every finger back to its open posture (-> kReleased).
  void release(double t) noexcept;

  GraspPhase phase() const noexcept { return phase_; }
  Strategy strategy() const noexcept { return strategy_; }
  const Diagnostics& diagnostics() const noexcept { return diag_; }
  const GraspPlan& plan() const noexcept { return plan_; }
  const ControllerParams& params() const noexcept { return params_; }
  const SpringNetwork& springs() const noexcept { return network_; }
  const ContactDetector& detector() const noexcept { return detector_; }

 private:
  void update_modes(const HandState& s) noexcept;
  // finger f's torque this cycle: its mode's law and gravity, before the springs [Nm]
  Eigen::Vector3d finger_law(int f, double prog, const HandState& s, std::uint32_t& grasp_mask,
                             std::uint32_t& collision_mask) noexcept;
  void approach_law(int f, double prog, const HandState& s, Eigen::Vector3d& tau) noexcept;
  // keeps finger f on its planned line, acting across it only (guide_stiffness); with hold, also
  // along it, towards where the fingertip was when the grasp was declared
  void line_guide(int f, bool hold, Eigen::Vector3d& tau) const noexcept;
  CartesianGains impedance_gains() const noexcept;
  // advances the squeeze ramp to time t unless the last command asked too much of a joint
  void advance_squeeze(double t) noexcept;
  // the largest |tau| / limit over the joints of the form [-]
  double demand_share(const FingerMatrix& tau) const noexcept;
  double grasp_rest_lengths(double t, std::uint32_t grasp_mask,
                            std::array<double, kMaxSprings>& rest) const noexcept;
  void record_cycle(const TorqueCommand& out, int clamped) noexcept;
  double progress(double t) const noexcept;
  // whether finger f's trajectory has reached its end at time t
  bool trajectory_ended(int f, double t) const noexcept;
  // whether finger f of the form has made its contact or given up at time t
  bool finger_decided(int f, double t) const noexcept;

  const HandModel* model_;
  GraspPlan plan_;
  Strategy strategy_;
  ControllerParams params_;
  SpringNetwork network_;
  ContactDetector detector_;
  std::uint32_t form_mask_ = 0;
  GraspPhase phase_ = GraspPhase::kOpen;
  std::array<FingerMode, kMaxFingers> mode_{};
  std::array<Eigen::Vector3d, kMaxFingers> q_contact_{};       // q(t_c) per finger
  std::array<Eigen::Vector3d, kMaxFingers> tip_grasped_{};     // fingertips when grasped [m]
  std::array<Eigen::Vector3d, kMaxFingers> trajectory_end_{};  // planned end, beyond the surface
  Eigen::Vector3d palm_g_ = Eigen::Vector3d::Zero();
  double closing_time_ = std::numeric_limits<double>::quiet_NaN();
  double grasp_time_ = std::numeric_limits<double>::quiet_NaN();
  double longest_ = 0.0;  // longest trajectory of the form [m]
  double drawn_time_ = std::numeric_limits<double>::quiet_NaN();  // first contact (adaptive) [s]
  std::array<double, kMaxSprings> draw_start_{};  // grasp spring lengths at the first contact [m]
  double squeeze_progress_ = 0.0;                 // 0 .. 1 along the squeeze ramp
  double squeeze_advanced_at_ =
      std::numeric_limits<double>::quiet_NaN();  // ramp last advanced at [s]
  double demand_share_ = 0.0;                    // demand_share() of the last command
  double release_time_ = 0.0;
  FingerMatrix last_command_ = FingerMatrix::Zero();
  HandKinematics kin_{};
  Diagnostics diag_{};
};

}  // namespace graspctl
