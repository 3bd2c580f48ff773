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

#include "controller/grasp_types.hpp"
#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! What the planner is told about the object, as a perception system would report it.
struct ExpectedObject {
  double radius = 0.015;       //!< radius of its cross-section where it is grasped [m]
  double height = 0.10;        //!< height of the object standing on the table [m]
  double grasp_height = 0.05;  //!< height above the table at which it is grasped [m]
};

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
//! closing direction, within joint limits, at the depth from the palm where the fingers can
//! follow their lines farthest past their grasp points. Throws ConfigError when the form does
//! not exist or the object cannot be grasped with it.
GraspPlan plan_grasp(const HandModel& model, int form_id, Approach approach,
                     const ExpectedObject& object);

}  // namespace graspctl
