#pragma once
//! Every parameter of the grasp controller, with the paper's defaults, the range each may take and
//! why, validation that names the offending parameter, and access by name for campaign files and
//! `--param name=value`.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace graspctl {

//! The values a parameter may take: an interval from min to max, either end closed or open.
struct ParameterRange {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;  //!< min itself is outside the range
  bool max_open = false;  //!< max itself is outside the range
  //! Whether value lies in the range (false for NaN).
  bool contains(double value) const noexcept;
  //! The range as an interval: "[0, 0.05]", "(0, 1]", "[1, 2)".
  std::string text() const;
};

//! What one controller parameter is: its name, unit, meaning, range and why the range is what it
//! is (for listings, the docs and the registry of a trial's parameters).
struct ControllerParamInfo {
  std::string_view name;     //!< the field's name, as set() takes it
  std::string_view unit;     //!< SI: "N/m", "s", "-" for a ratio, "cycles" for a count
  std::string_view meaning;  //!< one line
  ParameterRange range;      //!< what validate() accepts
  bool whole = false;        //!< a count or a mode: whole numbers only
  std::string_view source;   //!< why the range: a physical bound, a stability bound, a choice
};

//! How the damping along each virtual spring is chosen.
enum class DampingMode : std::uint8_t {
  //! Double diagonalization (eq. 9): d = 2 xi sqrt(k m_u) from the mass projected on the spring.
  kDoubleDiagonalization = 0,
  //! Given directly in Ns/m (grasp_damping, collision_damping).
  kGiven = 1,
};

//! The parameters of the grasp controller. All values are SI. By name, every field is reachable
//! through set(), get() and names(); the names are the field names below.
struct ControllerParams {
  // grasp springs between the thumb and every other finger of the form (eq. 2, 4)
  double grasp_stiffness = 220.0;    //!< K_1i [N/m] (the paper: 220 N/m)
  double grasp_damping = 100.0;      //!< damping along a grasp spring in kGiven mode [Ns/m]
  double grasp_damping_ratio = 0.7;  //!< xi_1i of double diagonalization (eq. 9) [-]

  // collision springs between adjacent non-thumb fingers (eq. 15, 17)
  double collision_stiffness = 160.0;    //!< K_i^c [N/m] (the paper: 160 N/m)
  double collision_damping = 80.0;       //!< damping along a collision spring in kGiven mode [Ns/m]
  double collision_damping_ratio = 0.7;  //!< xi of double diagonalization for collision springs [-]
  double safe_distance = 0.03;           //!< l_safe: collision springs repel only below it [m]

  //! Damping mode of every spring; by name "damping_mode": 0 double diagonalization, 1 given.
  DampingMode damping_mode = DampingMode::kDoubleDiagonalization;

  double cycle_period = 0.001;  //!< control cycle [s] (the paper: 1 kHz)

  // contact detection from the joint torque sensors (noise 0.005 Nm, see contact_detector.hpp)
  double contact_threshold = 0.01;  //!< |filtered external torque| that counts as contact [Nm]
  int contact_window = 8;           //!< moving-average length of the external torque [cycles]
  int contact_debounce = 3;         //!< consecutive filtered samples above threshold [cycles]

  //! K_tau of eq. (14) and (18), the same on every joint, 1 <= K_tau < 2 [-].
  double torque_feedback_gain = 1.0;

  // approach: joint-torque based Cartesian impedance of each fingertip along its trajectory
  double impedance_stiffness = 300.0;  //!< Cartesian stiffness of a fingertip [N/m]
  double impedance_damping = 4.0;      //!< Cartesian damping of a fingertip [Ns/m]
  double closing_speed = 0.05;         //!< speed of the desired point along a trajectory [m/s]
  //! how far beyond the planned surface point the trajectory ends, so that a finger of the
  //! non-adaptive strategy presses with impedance_stiffness * squeeze_depth [m]
  double squeeze_depth = 0.01;

  // joint impedance of the open posture (kOpen) and of the release
  double joint_stiffness = 2.0;  //!< [Nm/rad]
  double joint_damping = 0.01;   //!< [Nm s/rad]
  //! joint damping of a finger in compliant contact (k_p = 0) [Nm s/rad]
  double compliant_damping = 0.005;

  // adaptive strategy: rest lengths of the grasp springs
  //! while fingers are drawn to the object, the rest lengths are this much below the planned
  //! inter-finger distances, so that a drawn finger meets the object with a detectable force [m]
  double contact_preload = 0.01;
  //! speed at which each grasp spring's rest length shrinks from the fingers' distance at the first
  //! contact to its target, so that drawn fingers move no faster than this; 0: the rest lengths
  //! take their targets at once, as in the paper [m/s]
  double drawing_speed = 0.1;
  //! stiffness that keeps a finger driven by the springs on its planned line: it acts across the
  //! line only, so the springs alone move the finger along it; 0: the springs move the fingertip
  //! in all three directions, as the paper's law reads [N/m]
  double guide_stiffness = 300.0;
  //! adaptive: a finger drawn this long after the first contact without touching the object has
  //! missed it; the grasp closes on the fingers in contact (the thumb and at least one more) [s]
  double draw_timeout = 1.0;
  //! once every finger is in contact, the rest lengths ramp down by this much more [m]
  double squeeze = 0.01;
  double squeeze_time = 0.3;  //!< duration of that ramp [s]
  //! the squeeze ramp holds while any joint of the form is asked more than this share of its
  //! torque limit, so that the thumb, which opposes every other finger, never saturates and the
  //! springs' forces on the object stay balanced [-]
  double squeeze_torque_share = 0.8;

  // the grasp plan (controller/grasp_plan.hpp, docs/controller.md, The grasp plan)
  //! the approach-clearance rule: the error across the closing direction that the descent must
  //! clear, beside the error along it (half the opening minus half the object's width) [m]
  double across_margin = 0.010;
  //! clearance kept between the hand and the object's widened footprint on the way down, and
  //! between the palm or the fingertips and the table [m]
  double plan_clearance = 0.005;
  //! least gap between the surfaces of adjacent fingertips across their parallel lines [m]
  double tip_gap = 0.002;
  //! from the top, how far above or below a common depth from the palm each finger may touch
  //! the upright object [m]
  double depth_spread = 0.02;
  //! from the top, the non-thumb fingers fan round the object at most this far from the
  //! closing direction [rad]
  double fan_angle = 1.0471975511965976;
  //! without a grasp height of its own, an object is grasped no lower than this fraction of its
  //! height (the clearance rule may put it higher) [-]
  double least_grasp_fraction = 0.5;

  //! Throws ConfigError naming the first parameter outside its range (see info()), the range and
  //! the value found.
  void validate() const;

  //! Sets the parameter called name. Throws ConfigError listing the valid names for an unknown
  //! name, or naming the parameter for a value of the wrong kind (a fraction for a count).
  //! Does not validate ranges: call validate() after the last override.
  void set(std::string_view name, double value);
  //! The value of the parameter called name; throws ConfigError for an unknown name.
  double get(std::string_view name) const;
  //! Every parameter name, in declaration order.
  static std::vector<std::string_view> names();
  //! One line per parameter: name, unit and meaning (for --help and the docs).
  static std::string describe();
  //! Every parameter's name, unit, meaning, range and the range's source, in declaration order.
  static const std::vector<ControllerParamInfo>& info();
};

}  // namespace graspctl
