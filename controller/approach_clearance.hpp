#pragma once
//! The approach-clearance rule of the grasp plan (docs/controller.md, The grasp plan): on its way
//! to the pre-grasp pose (straight down from the top, straight towards the object from the side)
//! no part of the hand but the fingertip pads may enter the expected object widened by the error
//! the grasp is planned to absorb. The fingertip pad of a finger is its distal phalanx with the
//! fingertip sphere: the part a fingertip grasp touches with.
//!
//! Geometry in the object frame of grasp_plan.hpp (origin at the expected object's base centre,
//! z up, x the closing direction). The widened object is every point within the object's radius
//! of an error rectangle of half-widths (error.x along x, error.y across) about the expected
//! axis: an upright prism from the table to the top, or for a ball, a disk at the ball's centre
//! height. The hand's parts are spheres swept along segments (capsules; the palm's inner face as a
//! grid of points).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "controller/grasp_types.hpp"
#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"

namespace graspctl {

//! The expected object widened by the planned error.
struct WidenedObject {
  double radius = 0.0;  //!< of the object's cross-section [m]
  double height = 0.0;  //!< of its top above the table [m]
  bool ball = false;    //!< a ball (its widest cross-section at half its height), else upright
  Eigen::Vector2d error = Eigen::Vector2d::Zero();  //!< half-widths along x and across [m]
};

//! A part of the hand other than a fingertip pad: a capsule from a to b (a point when a = b).
struct HandPart {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;  //!< [m]
  int finger = -1;      //!< -1: the palm
  int link = -1;        //!< 0 proximal, 1 medial (the distal phalanx is the pad); -1: the palm
};

//! The hand's parts at the open posture q (3 x kMaxFingers) in the palm frame: every finger's
//! proximal and medial links (the distal phalanx and the fingertip are the pad) and the palm's
//! inner face.
std::vector<HandPart> hand_parts(const HandModel& model, const FingerMatrix& q);

//! The closest a part comes to the widened object on the approach, from far away to where it is
//! (a point of the object frame swept backwards along the approach), less the part's radius: its
//! clearance [m], negative where it enters.
double swept_clearance(const HandPart& part, const WidenedObject& object, Approach approach);

//! The least swept clearance of parts and which part has it.
struct Clearance {
  double clearance = 0.0;  //!< [m]
  int finger = -1;         //!< -1: the palm
  int link = -1;
};
Clearance least_clearance(const std::vector<HandPart>& parts, const WidenedObject& object,
                          Approach approach);

//! "the palm", "the index's proximal link".
std::string part_name(const HandModel& model, int finger, int link);

}  // namespace graspctl
