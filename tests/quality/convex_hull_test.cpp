// The convex hull through Qhull: a cube's facets, vertices and volume, flat inputs, and on random
// point clouds that every point lies inside every facet and every vertex on one.
#include "quality/convex_hull.hpp"

#include <gtest/gtest.h>

#include <random>

#include "controller/errors.hpp"
#include "tests/controller/property.hpp"

namespace graspctl::quality {
namespace {

Eigen::MatrixXd unit_cube_with_centre() {
  Eigen::MatrixXd p(3, 9);
  for (int k = 0; k < 8; ++k)
    p.col(k) << (k & 1), (k >> 1) & 1, (k >> 2) & 1;
  p.col(8) << 0.5, 0.5, 0.5;  // inside: not a vertex
  return p;
}

TEST(ConvexHull, AUnitCubeHasItsCornersAsVerticesAndVolumeOne) {
  const ConvexHull hull = convex_hull(unit_cube_with_centre());
  EXPECT_FALSE(hull.flat);
  EXPECT_EQ(hull.vertices, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_NEAR(hull.volume, 1.0, 1e-12);
  // triangulated: two facets per face, each a unit normal along an axis
  EXPECT_EQ(hull.offsets.size(), 12);
  for (Eigen::Index k = 0; k < hull.normals.cols(); ++k) {
    EXPECT_NEAR(hull.normals.col(k).norm(), 1.0, 1e-12);
    EXPECT_NEAR(hull.normals.col(k).cwiseAbs().maxCoeff(), 1.0, 1e-12);
  }
  EXPECT_NEAR(inner_distance(hull, Eigen::Vector3d(0.5, 0.5, 0.5)), 0.5, 1e-12);
  EXPECT_NEAR(inner_distance(hull, Eigen::Vector3d(0.2, 0.5, 0.7)), 0.2, 1e-12);
  EXPECT_EQ(inner_distance(hull, Eigen::Vector3d(0.0, 0.5, 0.5)), 0.0);  // on a face
  EXPECT_EQ(inner_distance(hull, Eigen::Vector3d(1.5, 0.5, 0.5)), 0.0);  // outside
}

TEST(ConvexHull, PointsThatSpanFewerDimensionsGiveAFlatHull) {
  Eigen::MatrixXd square(3, 4);
  square << 0, 1, 0, 1,  //
      0, 0, 1, 1,        //
      2, 2, 2, 2;
  const ConvexHull hull = convex_hull(square);
  EXPECT_TRUE(hull.flat);
  EXPECT_EQ(hull.volume, 0.0);
  EXPECT_TRUE(hull.vertices.empty());
  EXPECT_EQ(inner_distance(hull, Eigen::Vector3d(0.5, 0.5, 2.0)), 0.0);
  EXPECT_TRUE(convex_hull(Eigen::MatrixXd::Ones(6, 1)).flat);
}

TEST(ConvexHull, RefusesDimensionsItDoesNotHandle) {
  EXPECT_THROW((void)convex_hull(Eigen::MatrixXd::Random(1, 5)), Error);
  EXPECT_THROW((void)convex_hull(Eigen::MatrixXd::Random(9, 30)), Error);
}

// property: every point lies on the inner side of every facet, every vertex on some facet, and a
// point's inner distance is its distance to the nearest facet plane
TEST(ConvexHull, RandomCloudsLieInsideTheirFacetsAndTheirVerticesOnThem) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int c = 0; c < testing::property_cases(30); ++c) {
    const int dim = 2 + c % 5;  // 2 to 6
    const int n = dim + 2 + static_cast<int>(rng() % 60);
    Eigen::MatrixXd p(dim, n);
    for (Eigen::Index i = 0; i < p.size(); ++i)
      p.data()[i] = normal(rng);
    const ConvexHull hull = convex_hull(p);
    ASSERT_FALSE(hull.flat);
    const Eigen::MatrixXd side = (hull.normals.transpose() * p).colwise() + hull.offsets;
    EXPECT_LE(side.maxCoeff(), 1e-9);
    for (const int v : hull.vertices)
      EXPECT_GE(side.col(v).maxCoeff(), -1e-9) << "vertex " << v << " lies on no facet";
    EXPECT_GT(hull.volume, 0.0);
    const Eigen::VectorXd mean = p.rowwise().mean();
    const double expected = -((hull.normals.transpose() * mean) + hull.offsets).maxCoeff();
    EXPECT_NEAR(inner_distance(hull, mean), expected, 1e-12);
    EXPECT_GT(expected, 0.0);
  }
}

}  // namespace
}  // namespace graspctl::quality
