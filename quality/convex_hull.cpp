#include "quality/convex_hull.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "controller/errors.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace graspctl::quality {
namespace {

constexpr double kRankTolerance = 1e-9;  // relative to the points' largest spread

// the dimension the points span: the rank of their differences from their mean
int affine_rank(const Eigen::MatrixXd& points) {
  if (points.cols() < 2) return 0;
  const Eigen::MatrixXd centred = points.colwise() - points.rowwise().mean();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(centred);
  lu.setThreshold(kRankTolerance);
  return static_cast<int>(lu.rank());
}

// Qhull's messages go to a memory stream, so that a failure's text reaches the error
class MessageStream {
 public:
  MessageStream() : file_(open_memstream(&text_, &size_)) {}
  ~MessageStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(text_);  // NOLINT(cppcoreguidelines-no-malloc): open_memstream's buffer
  }
  MessageStream(const MessageStream&) = delete;
  MessageStream& operator=(const MessageStream&) = delete;
  FILE* file() const noexcept { return file_; }
  std::string text() {
    if (file_ != nullptr) std::fflush(file_);
    return text_ != nullptr ? std::string(text_, size_) : std::string();
  }

 private:
  char* text_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_;
};

// one run of Qhull, its memory freed at the end of the scope whatever happens
class Qhull {
 public:
  explicit Qhull(FILE* messages) { qh_zero(&qh_, messages); }
  ~Qhull() {
    qh_freeqhull(&qh_, !qh_ALL);
    int long_left = 0;
    int short_left = 0;
    qh_memfreeshort(&qh_, &long_left, &short_left);
  }
  Qhull(const Qhull&) = delete;
  Qhull& operator=(const Qhull&) = delete;
  qhT* get() noexcept { return &qh_; }

 private:
  qhT qh_{};
};

ConvexHull read_hull(qhT* qh, const Eigen::MatrixXd& points, const coordT* first) {
  const int dim = static_cast<int>(points.rows());
  ConvexHull hull;
  hull.normals.resize(dim, qh->num_facets);
  hull.offsets.resize(qh->num_facets);
  int k = 0;
  facetT* facet = nullptr;
  FORALLfacets {
    for (int d = 0; d < dim; ++d)
      hull.normals(d, k) = facet->normal[d];
    hull.offsets(k) = facet->offset;
    ++k;
  }
  hull.normals.conservativeResize(dim, k);
  hull.offsets.conservativeResize(k);
  vertexT* vertex = nullptr;
  FORALLvertices {
    hull.vertices.push_back(static_cast<int>((vertex->point - first) / dim));
  }
  std::sort(hull.vertices.begin(), hull.vertices.end());
  qh_getarea(qh, qh->facet_list);
  hull.volume = qh->totvol;
  return hull;
}

}  // namespace

ConvexHull convex_hull(const Eigen::MatrixXd& points) {
  const int dim = static_cast<int>(points.rows());
  if (dim < 2 || dim > 8)
    throw Error(fmt::format("convex hull: expected points in 2 to 8 dimensions, found {}", dim));
  if (affine_rank(points) < dim) {
    ConvexHull flat;
    flat.normals.resize(dim, 0);
    flat.flat = true;
    return flat;
  }
  // Qhull reads the points column by column, as Eigen stores them
  Eigen::MatrixXd copy = points;
  MessageStream messages;
  Qhull qh(messages.file());
  char options[] = "qhull Qt";
  const int status = qh_new_qhull(qh.get(), dim, static_cast<int>(points.cols()), copy.data(),
                                  False, options, nullptr, messages.file());
  if (status != 0)
    throw Error(fmt::format("convex hull of {} points in {} dimensions: Qhull failed ({}): {}",
                            points.cols(), dim, status, messages.text()));
  return read_hull(qh.get(), points, copy.data());
}

double inner_distance(const ConvexHull& hull, const Eigen::VectorXd& origin) {
  if (hull.flat || hull.offsets.size() == 0) return 0.0;
  // the signed distances of origin from the facets' planes: all negative inside
  const Eigen::VectorXd signed_distance = (hull.normals.transpose() * origin) + hull.offsets;
  const double nearest = -signed_distance.maxCoeff();
  return nearest > 0.0 ? nearest : 0.0;
}

}  // namespace graspctl::quality
