#pragma once
//! The immutable description of a multi-finger hand: fingers, their mounting on the palm, link
//! geometry, masses and inertias, joint and torque limits, and the finger forms. Built once (from a
//! data file or in code), validated, then shared read-only by the controller, the simulation and
//! the drivers.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace graspctl {

//! Most fingers a hand may have; per-cycle buffers are sized by it, so cycles never allocate.
inline constexpr int kMaxFingers = 5;
//! Actuated joints (degrees of freedom) per finger: abduction, base flexion, medial flexion.
inline constexpr int kDofPerFinger = 3;
//! Physical joints per finger: the three actuated ones and the distal joint, coupled 1:1 to the
//! medial joint.
inline constexpr int kJointsPerFinger = 4;
//! Links per finger: proximal, medial, distal.
inline constexpr int kLinksPerFinger = 3;

//! Index of an actuated joint within a finger.
enum class Dof : int { kAbduction = 0, kBaseFlexion = 1, kMedialFlexion = 2 };

//! Limits of one actuated joint.
struct JointLimits {
  double lower = 0.0;         //!< lowest position [rad]
  double upper = 0.0;         //!< highest position [rad]
  double max_torque = 0.0;    //!< largest torque the actuator may be commanded [Nm]
  double max_velocity = 0.0;  //!< largest speed the joint is rated for [rad/s]
  double armature = 0.0;      //!< reflected rotor inertia of the actuator [kg m^2]
  double damping = 0.0;       //!< viscous joint friction [Nm s/rad]
};

//! One rigid link of a finger, a capsule along its own z axis from its joint.
struct LinkModel {
  double length = 0.0;  //!< joint axis to the next joint axis (or to the fingertip centre) [m]
  double radius = 0.0;  //!< radius of the capsule used for collisions and pictures [m]
  double mass = 0.0;    //!< [kg]
  double com = 0.5;     //!< centre of mass along the link, as a fraction of its length [-]
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  //!< principal inertia at the com [kg m^2] (3)
};

//! One finger. Its base frame sits on the palm at palm_T_base: z points along the straight finger,
//! x is the direction in which flexion bends it, y completes the right-handed frame. Abduction
//! turns the finger about the base x axis; both flexion joints (and the coupled distal one) turn
//! about the y axis of the abducted finger. The fingertip centre is the end of the distal link; the
//! fingertip is a sphere of tip_radius around it.
struct FingerModel {
  std::string name;       //!< "thumb", "index", ...
  bool is_thumb = false;  //!< the thumb opposes every other finger
  Eigen::Isometry3d palm_T_base = Eigen::Isometry3d::Identity();  //!< mounting on the palm
  std::array<JointLimits, kDofPerFinger> joints{};  //!< abduction, base flexion, medial flexion
  std::array<LinkModel, kLinksPerFinger> links{};   //!< proximal, medial, distal
  double tip_radius = 0.0;                          //!< fingertip sphere [m]
  double distal_coupling = 1.0;                     //!< distal angle = coupling * medial angle [-]
  double friction = 1.0;  //!< Coulomb friction coefficient of the skin [-]
};

//! The palm, a box in the palm frame (origin at the centre of the palm's inner face, z pointing out
//! of the palm towards the fingers' side).
struct PalmModel {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  //!< box edge lengths [m] (3)
  double mass = 0.0;                               //!< palm and actuators [kg]
};

//! A finger form: which fingers take part in a grasp.
struct FingerForm {
  int id = 0;                //!< the number users name it by: 2, 3 or 5
  std::vector<int> fingers;  //!< indices into HandModel::fingers(), the thumb first
};

//! The immutable hand description. Construct it through from_file(), from_toml() or the
//! constructor, which validates everything and throws ModelError naming the offending field.
class HandModel {
 public:
  HandModel(std::string name, PalmModel palm, std::vector<FingerModel> fingers,
            std::vector<FingerForm> forms, double open_gap);

  //! Loads and validates a hand model file (TOML). Errors name the file, line and field.
  static HandModel from_file(const std::filesystem::path& path);
  //! Parses a hand model from TOML text; source names it in error messages.
  static HandModel from_toml(std::string_view text, std::string_view source);

  const std::string& name() const noexcept { return name_; }
  const PalmModel& palm() const noexcept { return palm_; }
  int finger_count() const noexcept { return static_cast<int>(fingers_.size()); }
  const FingerModel& finger(int i) const { return fingers_.at(static_cast<std::size_t>(i)); }
  const std::vector<FingerModel>& fingers() const noexcept { return fingers_; }
  //! Index of the thumb.
  int thumb() const noexcept { return thumb_; }
  //! Index of the finger called name; throws ModelError if there is none.
  int finger_index(std::string_view name) const;
  //! Actuated joints of the whole hand.
  int dof_count() const noexcept { return finger_count() * kDofPerFinger; }
  //! Physical joints of the whole hand (actuated plus coupled).
  int joint_count() const noexcept { return finger_count() * kJointsPerFinger; }

  const std::vector<FingerForm>& forms() const noexcept { return forms_; }
  bool has_form(int id) const noexcept;
  //! The form with that id; throws ConfigError listing the forms that exist.
  const FingerForm& form(int id) const;

  //! Gap between the thumb's and the other fingers' fingertip surfaces in the open pre-grasp
  //! posture, along the closing direction (the paper's 120 mm) [m].
  double open_gap() const noexcept { return open_gap_; }
  //! How far finger f's fingertip centre stands from the middle of the opening in the open
  //! posture: half the gap plus its tip radius [m].
  double open_half_width(int f) const noexcept;
  //! Total mass of palm and fingers [kg].
  double total_mass() const noexcept;

 private:
  void validate() const;

  std::string name_;
  PalmModel palm_;
  std::vector<FingerModel> fingers_;
  std::vector<FingerForm> forms_;
  double open_gap_ = 0.0;
  int thumb_ = -1;
};

}  // namespace graspctl
