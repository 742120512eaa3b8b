// The ground a mesh covers seen from above: the union of its triangles projected on the
// xy-plane of a z-up frame. Answers whether a point lies on covered ground, and how much of a
// triangle does not. Scan merging keeps only triangles that the scans' ground holds entirely,
// so that no merged surface lies where no scan saw.
#pragma once

#include <array>
#include <vector>

#include "itmnav/core/types.h"
#include "itmnav/core/xy_bins.h"

namespace itmnav::terrain {

/// A triangle seen from above: its corners counter-clockwise and its bounding box.
struct XyTriangle {
  std::array<Eigen::Vector2d, 3> corner;
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
};

class XyCoverage {
 public:
  XyCoverage() = default;
  /// `mesh` in a frame whose z is up.
  explicit XyCoverage(const TriangleMesh& mesh);

  bool empty() const { return triangles_.empty(); }
  /// Triangles that are not flat seen from above (the others cover nothing).
  std::size_t triangleCount() const { return triangles_.size(); }
  /// p (its x and y) lies in or on one of the triangles.
  bool covers(const Point& p) const;
  /// The triangles (not flat seen from above) whose bounding boxes may overlap [min, max]
  /// (x, y), each once.
  void trianglesNear(const Point& min, const Point& max, std::vector<int>& out) const;
  const XyTriangle& xyTriangle(int t) const { return triangles_[static_cast<std::size_t>(t)]; }
  /// The area of the triangles seen from above (overlaps counted once per triangle).
  double projectedArea() const { return projected_area_; }
  /// The triangles' bounding box (x, y; z as given).
  const Bounds& bounds() const { return box_; }

 private:
  /// Two bin grids: one fitted to the small triangles (a scan's dense rings), one to the large
  /// (its far ground), so neither lists a triangle under thousands of bins nor hundreds of
  /// triangles under one.
  struct Level {
    std::vector<int> ids;  ///< the triangles it holds
    XyBinIndex bins;       ///< over positions in `ids`
  };
  std::vector<XyTriangle> triangles_;
  Level small_, large_;
  double tolerance_ = 1e-9;                  ///< metres, scaled by the extent
  double projected_area_ = 0;
  Bounds box_;
};

/// The area of triangle a, b, c (x, y) that none of `coverages` covers, computed exactly (up to
/// rounding): the triangle less every covering triangle near it, as convex pieces. Folds,
/// overlaps and flat triangles of the coverages need no special care.
double uncoveredArea(const std::vector<const XyCoverage*>& coverages, const Point& a, const Point& b, const Point& c);

/// Measured by sampling on a square grid of `step` metres (each sample standing for step^2):
/// the area within `radius` of `centre` (x, y) that `coverage` leaves uncovered (a map's shadows,
/// blind spot and gaps near its sensor), counting only ground inside `within` (x, y) when given
/// (a world's extent: beyond it there is no terrain to see).
double uncoveredAreaInDisk(const XyCoverage& coverage, const Point& centre, double radius, double step = 0.02,
                           const Bounds* within = nullptr);
/// The same for ground that none of `coverages` covers: where several scans together left a
/// shadow (the least shadow any merge of them can have).
double uncoveredAreaInDisk(const std::vector<const XyCoverage*>& coverages, const Point& centre, double radius,
                           double step = 0.02, const Bounds* within = nullptr);
/// The area `surface` covers that none of `seen` does (surface over ground no scan saw).
double areaOutside(const XyCoverage& surface, const std::vector<const XyCoverage*>& seen, double step = 0.02);

}  // namespace itmnav::terrain
