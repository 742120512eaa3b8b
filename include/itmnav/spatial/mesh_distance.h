// Exact point-to-mesh distances (Embree BVH point queries), used to measure error bounds.
#pragma once

#include <limits>
#include <memory>

#include "itmnav/core/types.h"

namespace itmnav::spatial {

class MeshDistance {
 public:
  explicit MeshDistance(const TriangleMesh& mesh);
  ~MeshDistance();
  MeshDistance(const MeshDistance&) = delete;
  MeshDistance& operator=(const MeshDistance&) = delete;
  /// Distance from p to the nearest point of the mesh, searched within `max_radius`
  /// (returns infinity when nothing is that close).
  double distance(const Point& p, double max_radius = std::numeric_limits<double>::infinity()) const;
  struct Closest {
    Point point = Point::Zero();
    int triangle = -1;  ///< -1: nothing within the radius
    double distance = std::numeric_limits<double>::infinity();
  };
  /// The nearest point of the mesh to p within `max_radius`, and its triangle.
  Closest closest(const Point& p, double max_radius = std::numeric_limits<double>::infinity()) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct BoundCheck {
  double forward_max_m = 0;  ///< max over the points of `reference` of the distance to `mesh`
  double reverse_max_m = 0;  ///< max over dense samples of `mesh` of the distance to `reference`
  std::size_t reverse_samples = 0;
  double spacing_m = 0;      ///< the sample spacing used (coarser than asked when the budget required)
};

/// Measures both directions of the decimation bound: every vertex of `reference` against
/// `mesh`, and samples of every triangle of `mesh` (edges split so samples are at most
/// `spacing_m` apart, 24 pieces per edge at most) against `reference`. Parallel. At most
/// `max_samples` reverse samples: beyond it the spacing is made coarser (BoundCheck::spacing_m).
BoundCheck measureBound(const TriangleMesh& reference, const TriangleMesh& mesh, double spacing_m = 0.05,
                        std::size_t max_samples = 10000000);

}  // namespace itmnav::spatial
