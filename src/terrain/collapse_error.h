// Internal to decimation: the error of a candidate collapse v -> w, measured exactly against
// every original point the change touches, in both directions (the error-bounded
// simplification of Klein, Liebich and Strasser, "Mesh reduction with error control", IEEE
// Visualization 1996, and of Cohen et al., "Simplification envelopes", SIGGRAPH 1996: a
// collapse is accepted only if the new surface stays within the bound of the original one).
//
// Forward: each original point assigned to v's star against the new fan triangle covering it
// in the (azimuth, elevation) plane. Reverse: at the corners of the overlay of the new fan with
// the original mesh (those points, and where original edges cross the new edges; between them
// both surfaces are linear, so the distance peaks at such a corner), the new surface against
// the original triangles there (DecimationBound::both) or along the line of sight
// (line_of_sight). Next to the boundary errors are always also measured along the line of
// sight. The plan it fills is what the collapse then applies.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "collapse_topology.h"
#include "itmnav/core/types.h"
#include "itmnav/terrain/decimation.h"
#include "segment_walk.h"

namespace itmnav::terrain::detail {

/// A triangle of a candidate's fan: its vertices, its corners in the parameter plane with its
/// signed doubled area there, and (once the fan is valid) its plane, which the errors along the
/// line of sight read (so it is set only where they are taken: at the boundary, or with the
/// line-of-sight bound).
struct FanTriangle {
  std::array<int, 3> corners;
  Eigen::Vector2d a, b, c;
  double area;
  double inv_area;  ///< 1 / area: the barycentric coordinates of every point tested against it
  Vector normal = Vector::Zero();  ///< (b - a) x (c - a) in 3D, not normalized
  double normal_norm = 0, normal_dot_a = 0;
  bool at_boundary = false;  ///< a corner lies on the mesh boundary
};

/// A new edge and the fan triangles on either side (right: none on the star's rim, where the
/// other side is an outer triangle the collapse leaves alone).
struct CrossEdge {
  int a, b;
  int left, right;  ///< indices into the fan; right kNone on the rim
};

/// What the evaluation found and the collapse applies: v, its star and ring, the points
/// assigned to the star with the fan triangle each falls in and its error, the fan of w.
struct CollapsePlan {
  int v = kNone, w = kNone;
  double error = std::numeric_limits<double>::infinity();
  Star star;                       ///< v's
  std::vector<int> points;         ///< v itself, then the points assigned to its star's triangles
  std::vector<int> point_fan;      ///< per point, the fan triangle it lies in (negative: -1 - the nearest, none covers it)
  std::vector<double> point_error; ///< ... and its error (exact: within the bound)
  std::vector<FanTriangle> fan;    ///< the new triangles, in the order of v's surviving star triangles
};

/// Per-thread working storage of the measurements.
struct MeasureScratch {
  std::vector<CrossEdge> edges;
  std::vector<std::pair<int, int>> w_edges;  ///< per fan edge at w: its other end, its index in edges
  Star w_star;                               ///< for the link condition
};

class CollapseError {
 public:
  /// `outside[p]`: point p was cut off by an earlier boundary collapse (it may lie outside
  /// every new triangle).
  CollapseError(const PolarMesh& mesh, const CollapseTopology& topology, const SegmentWalk& walk, const DecimationOptions& options,
                const std::vector<char>& outside)
      : m_(mesh), topology_(topology), walk_(walk), o_(options), outside_(outside) {}

  /// Sign of the mesh's triangles in the parameter plane (all share it).
  double meshSign(int t) const;

  /// The worst error of collapsing plan.v into w (its star, ring and points already in the
  /// plan), or infinity when the collapse is invalid (flips, leaves the mesh, breaks the link
  /// condition). Within `limit` the plan's fan, point_fan and point_error are those of w.
  double measure(CollapsePlan& plan, int w, double sign, double limit, MeasureScratch& s) const;

 private:
  bool buildFan(const CollapsePlan& plan, int w, double sign, std::vector<FanTriangle>& out) const;
  double boundaryChainError(int from, int to, double bound) const;
  double crossingError(const std::vector<FanTriangle>& tris, int w, bool boundary_star, double az, double bound, MeasureScratch& s) const;
  double errorAgainst(const Point& x, double range, const FanTriangle& t, double bound = std::numeric_limits<double>::infinity(),
                      double upper = -1) const;
  double onRay(const Point& x, double range, const FanTriangle& t) const;
  double reverseAtVertex(int p, const Point& y, double bound) const;
  double reverseOnEdge(int p, int q, const Point& y, double bound) const;
  double pointError(int p, const std::vector<FanTriangle>& tris, double az, int* which,
                    double bound = std::numeric_limits<double>::infinity()) const;
  Eigen::Vector2d param(int v, double az_ref) const { return walk_.param(v, az_ref); }

  const PolarMesh& m_;
  const CollapseTopology& topology_;
  const SegmentWalk& walk_;
  const DecimationOptions& o_;
  const std::vector<char>& outside_;
};

}  // namespace itmnav::terrain::detail
