#pragma once
//! The grasp plan: for a finger form, an approach and the expected object, where every finger
//! opens, where it is planned to touch the object, the straight fingertip trajectory between the
//! two, the rest lengths of the grasp springs, and where the palm must be relative to the object.
//!
//! Frames. The palm frame is the hand model's. The object frame has its origin at the expected
//! object's base centre on the table and z up; its x axis is the closing direction: every
//! fingertip trajectory is parallel to the palm's x axis, and the palm's x axis is the object
//! frame's x axis for both approaches. Top: the palm faces down (palm z = -object z) and the
//! object's axis is the palm's z axis. Side: the palm faces the object horizontally (palm z =
//! object y, palm y = -object z); the object's axis is the palm's -y axis, so each finger touches
//! the object at its own height.
//!
//! Planning (set-up code) allocates and throws ConfigError when the object cannot be grasped with
//! the form (too large for the opening, a finger that cannot reach its point within its joint
//! limits, a palm that would hit the table).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "controller/controller_params.hpp"
#include "controller/grasp_types.hpp"
#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! What the planner is told about the object, as a perception system would report it.
struct ExpectedObject {
  double radius = 0.015;       //!< radius of its cross-section where it is grasped [m]
  double height = 0.10;        //!< height of the object standing on the table [m]
  double grasp_height = 0.05;  //!< height above the table at which it is grasped [m]
  //! the grasp height is the object's own (its catalogue entry names one): from the top the
  //! plan keeps it where the approach-clearance rule allows; else the rule chooses it
  bool own_grasp_height = false;
  bool ball = false;  //!< a ball: widest at half its height, else upright (a prism)
};

//! The planner's parameters (ControllerParams' plan fields; plan_params() copies them).
struct PlanParams {
  double across_margin = 0.010;           //!< error across the closing direction to clear [m]
  double clearance = 0.005;               //!< of the hand from the widened object and the table [m]
  double tip_gap = 0.002;                 //!< between adjacent fingertips across their lines [m]
  double depth_spread = 0.02;             //!< top: each finger's depth about the common one [m]
  double fan_angle = 1.0471975511965976;  //!< top: the fan's widest angle from x [rad]
  double fan_spacing = 0.03;  //!< top: fingertip centres this far apart on the fan (l_safe) [m]
  double least_grasp_fraction = 0.5;  //!< the lowest chosen grasp height / the height [-]
};

//! The plan's parameters from the controller's: its plan fields and l_safe as the fan spacing.
PlanParams plan_params(const ControllerParams& params) noexcept;

//! How the approach clears the expected object widened by the planned error (the
//! approach-clearance rule, approach_clearance.hpp).
struct DescentClearance {
  //! the error the grasp is planned to absorb: half-widths along x (half the opening less half
  //! the object's width) and across (PlanParams::across_margin) [m]
  Eigen::Vector2d error = Eigen::Vector2d::Zero();
  double clearance = 0.0;  //!< least clearance of a part but the pads from the widened object [m]
  int finger = -1;         //!< the part that has it: a finger, or -1 for the palm
  int link = -1;           //!< 0 proximal, 1 medial; -1: the palm
  bool clear = false;      //!< clearance of at least PlanParams::clearance: the rule holds
  //! of the error rectangle's grid of offsets (kExposureStep apart), how many put the object where
  //! a part but the pads strikes it on the approach, and the bounds of those offsets [m]
  int cells = 0;
  int exposed_cells = 0;
  Eigen::Vector2d exposed_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d exposed_max = Eigen::Vector2d::Zero();
};
//! the grid of offsets on which DescentClearance counts the exposed zone [m]
inline constexpr double kExposureStep = 0.0025;

//! The plan of one finger. Positions are fingertip centres in the palm frame [m].
struct FingerPlan {
  bool in_form = false;  //!< fingers outside the form are parked at q_open and never close
  Eigen::Vector3d q_open = Eigen::Vector3d::Zero();   //!< open pre-grasp (or parked) posture [rad]
  Eigen::Vector3d q_grasp = Eigen::Vector3d::Zero();  //!< posture at the planned grasp point [rad]
  Eigen::Vector3d open_point = Eigen::Vector3d::Zero();  //!< fingertip at q_open [m]
  //! where the fingertip touches the expected object: its centre at tip_radius from the surface
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();
  //! unit vector from open_point towards grasp_point: +x for the thumb, -x for the others [-]
  Eigen::Vector3d closing_direction = Eigen::Vector3d::Zero();
  double trajectory_length = 0.0;  //!< |grasp_point - open_point| [m]
};

//! A fingertip as seen from above in the object frame, for the success maps (x, y) [m].
struct TopViewFinger {
  bool in_form = false;
  Eigen::Vector2d footprint = Eigen::Vector2d::Zero();   //!< fingertip centre at the open posture
  double footprint_radius = 0.0;                         //!< fingertip sphere radius [m]
  Eigen::Vector2d arrow_from = Eigen::Vector2d::Zero();  //!< planned trajectory, start
  Eigen::Vector2d arrow_to = Eigen::Vector2d::Zero();    //!< planned trajectory, grasp point
  //! the whole finger at the open posture: where its links start (proximal, medial, distal) and
  //! its fingertip centre, and the links' radii [m]
  std::array<Eigen::Vector2d, kLinksPerFinger + 1> chain{};
  std::array<double, kLinksPerFinger> link_radius{};
};

//! A grasp plan. Per-finger arrays are indexed by the hand model's finger index.
struct GraspPlan {
  int form_id = 0;  //!< 2, 3 or 5
  Approach approach = Approach::kTop;
  ExpectedObject object;
  int finger_count = 0;                 //!< fingers of the hand
  int form_size = 0;                    //!< fingers of the form (n)
  std::array<int, kMaxFingers> form{};  //!< finger indices of the form, the thumb first (n)
  std::array<FingerPlan, kMaxFingers> fingers{};
  //! rest length of grasp spring k (thumb to form[k+1]): the planned inter-finger distance
  //! |grasp_point(thumb) - grasp_point(form[k+1])| [m] (n - 1)
  std::array<double, kMaxFingers - 1> rest_lengths{};
  //! depth of the grasped cross-section's centre from the palm along the palm's z axis [m]
  double grasp_depth = 0.0;
  //! the expected object's axis point at grasp height, in the palm frame [m]
  Eigen::Vector3d palm_p_object = Eigen::Vector3d::Zero();
  //! pose of the palm in the object frame at the moment the fingers start closing
  Eigen::Isometry3d object_T_palm = Eigen::Isometry3d::Identity();
  //! the fingertips seen from above, in the object frame
  std::array<TopViewFinger, kMaxFingers> top_view{};
  //! how the approach clears the object (object.grasp_height is the height the plan chose)
  DescentClearance descent;

  //! The open postures of every finger (3 x kMaxFingers) [rad], for the simulation's start.
  FingerMatrix open_posture() const noexcept;
  //! A point along finger f's planned trajectory, s from 0 (open) to 1 (grasp point) and beyond
  //! (past the surface, into the object) [m].
  Eigen::Vector3d trajectory_point(int f, double s) const noexcept;
  //! A palm-frame point expressed in the object frame [m].
  Eigen::Vector3d to_object(const Eigen::Vector3d& palm_p) const noexcept;
};

//! Plans a grasp of the expected object with finger form form_id from approach. Open postures
//! leave model.open_gap() between the thumb's and the other fingers' tip surfaces along the
//! closing direction, within joint limits. Of the depths from the palm (and from the top, the
//! grasp heights) at which the approach clears the widened object (DescentClearance), the one
//! where the fingers can follow their lines farthest past their grasp points; where none clears,
//! the one that clears it most, reporting the exposed zone. Throws ConfigError when the form does
//! not exist or the object cannot be grasped with it.
GraspPlan plan_grasp(const HandModel& model, int form_id, Approach approach,
                     const ExpectedObject& object, const PlanParams& params = {});

}  // namespace graspctl
