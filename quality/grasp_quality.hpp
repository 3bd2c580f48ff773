#pragma once
//! The quality of a grasp from its contacts (Ferrari and Canny, "Planning optimal grasps", ICRA
//! 1992; the measures GraspIt! reports): each contact's Coulomb cone linearised into edges, the
//! edges' wrenches about the object's centre of mass with torques divided by a characteristic
//! length, and on the grasp wrench space they span the epsilon (the radius of the largest ball
//! about the origin inside it) and the volume. A grasp that is not force-closure has epsilon 0.
//! The L-infinity variant (each normal force at most 1) is not computed: its space is the
//! Minkowski sum of the contacts' cones, whose hull grows exponentially with the contacts.
//! docs/quality.md has the definitions.

#include <Eigen/Core>
#include <span>

namespace graspctl::quality {

//! One contact on the object.
struct Contact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    //!< where [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  //!< unit, pointing into the object
  double friction = 0.5;                              //!< Coulomb coefficient [-]
  //! a soft contact's torque about its normal per unit normal force [m]; 0: a point contact with
  //! friction (two of which cannot resist a torque about the line that joins them)
  double torsion = 0.0;
};

//! How the wrench space is built.
struct QualityParams {
  int cone_edges = 8;  //!< edges of each linearised friction cone, 3 to 64
  //! the characteristic length that torques are divided by, so that a unit force and a unit
  //! torque weigh alike [m]
  double torque_scale = 0.05;
};

//! The measures of one grasp on its L1 wrench space (the contacts' normal forces sum to at most
//! 1, GraspIt!'s default); 0 where the space is flat or does not hold the origin inside.
struct GraspQuality {
  bool force_closure = false;  //!< the origin lies strictly inside the wrench space
  double epsilon = 0.0;        //!< in units of a unit normal force [-]
  double volume = 0.0;         //!< the wrench space's 6-D volume [-]
};

//! The wrenches of contact's cone edges about centre, scaled by params (6 x edges, plus two
//! columns of torsion when the contact has it): a unit normal force plus friction times a
//! unit tangent on each edge.
Eigen::Matrix<double, 6, Eigen::Dynamic> contact_wrenches(const Contact& contact,
                                                          const Eigen::Vector3d& centre,
                                                          const QualityParams& params);

//! Every contact's wrenches (contact_wrenches) side by side: the points whose hull is the grasp
//! wrench space.
Eigen::Matrix<double, 6, Eigen::Dynamic> grasp_wrenches(std::span<const Contact> contacts,
                                                        const Eigen::Vector3d& centre,
                                                        const QualityParams& params);

//! The quality of the grasp of contacts about the object's centre of mass. Throws ConfigError for
//! params out of range, a non-finite contact or a normal that is not of unit length.
GraspQuality grasp_quality(std::span<const Contact> contacts, const Eigen::Vector3d& centre,
                           const QualityParams& params);

}  // namespace graspctl::quality
