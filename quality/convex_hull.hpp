#pragma once
//! The convex hull of points in 2 to 8 dimensions, by Qhull (libqhull_r): its facets' outward
//! normals and offsets, its vertices and its volume.

#include <Eigen/Core>
#include <vector>

namespace graspctl::quality {

//! A hull: each facet k is the half-space normals.col(k) . x + offsets(k) <= 0, normals of unit
//! length pointing out.
struct ConvexHull {
  Eigen::MatrixXd normals;    //!< dim x facets
  Eigen::VectorXd offsets;    //!< facets
  std::vector<int> vertices;  //!< indices of the input points that are the hull's vertices
  double volume = 0.0;        //!< in the points' units to the power dim
  //! the points span fewer than dim dimensions: no facets, no vertices, volume 0
  bool flat = false;
};

//! The hull of the columns of points (dim x n). Points that span fewer than dim dimensions (an
//! affine rank below dim, relative tolerance 1e-9) give a flat hull without calling Qhull.
//! Throws graspctl::Error when Qhull fails on full-dimensional points.
ConvexHull convex_hull(const Eigen::MatrixXd& points);

//! The distance from origin to the hull's boundary when origin lies strictly inside it, else 0
//! (on or outside the boundary, or a flat hull).
double inner_distance(const ConvexHull& hull, const Eigen::VectorXd& origin);

}  // namespace graspctl::quality
