#include "collapse_error.h"

#include <algorithm>
#include <cmath>

#include "itmnav/core/distance.h"

namespace itmnav::terrain::detail {
namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

double CollapseError::meshSign(int t) const {
  const int a = topology_.vertex(3 * t), b = topology_.vertex(3 * t + 1), c = topology_.vertex(3 * t + 2);
  const double az = m_.azimuth[a];
  return orient2d(param(a, az), param(b, az), param(c, az)) > 0 ? 1.0 : -1.0;
}

/// New fan triangles of collapse v -> w (corner order kept), or false if invalid.
bool CollapseError::buildFan(const CollapsePlan& plan, int w, double sign, std::vector<FanTriangle>& out) const {
  const int v = plan.v;
  const std::vector<int>& ring = plan.star.ring;
  out.clear();
  for (int h : plan.star.half_edges) {
    const int t = h / 3;
    const int a = topology_.vertex(nextHalf(h)), b = topology_.vertex(prevHalf(h));
    if (a == w || b == w) continue;
    std::array<int, 3> tri = {topology_.vertex(3 * t), topology_.vertex(3 * t + 1), topology_.vertex(3 * t + 2)};
    for (int& x : tri) x = x == v ? w : x;
    const double az = m_.azimuth[w];
    const Eigen::Vector2d p0 = param(tri[0], az), p1 = param(tri[1], az), p2 = param(tri[2], az);
    const double area = orient2d(p0, p1, p2);
    if (area * sign <= 1e-6 * std::max((p1 - p0).squaredNorm(), (p2 - p0).squaredNorm())) return false;  // flipped or a sliver
    out.push_back({tri, p0, p1, p2, area, 1.0 / area});
  }
  if (out.empty()) return false;
  if (plan.star.boundary) {
    // The new boundary edge must not leave the old region: v's boundary corner is convex
    // or straight (the triangle (v, first, last) has the mesh's orientation or none).
    const double az = m_.azimuth[v];
    const double o = orient2d(param(v, az), param(ring.front(), az), param(ring.back(), az)) * sign;
    const double scale = (param(ring.front(), az) - param(v, az)).squaredNorm() + (param(ring.back(), az) - param(v, az)).squaredNorm();
    if (ring.size() == 2 ? false : o < -1e-9 * scale) return false;
  }
  return true;
}

double CollapseError::measure(CollapsePlan& plan, int w, double sign, double limit, MeasureScratch& s) const {
  if (topology_.locked(w)) return kInfinity;
  if (!buildFan(plan, w, sign, plan.fan)) return kInfinity;
  const bool boundary = plan.star.boundary;
  const double bound = std::min(limit, o_.max_error_m);
  if (boundary && boundaryChainError(plan.star.ring.back(), plan.star.ring.front(), bound) > bound) return kInfinity;
  // The plane is read only along the line of sight (onRay): with that bound, or next to the boundary.
  const bool line_of_sight = o_.bound == DecimationBound::line_of_sight;
  for (FanTriangle& t : plan.fan) {
    t.at_boundary = topology_.onBoundary(t.corners[0]) || topology_.onBoundary(t.corners[1]) || topology_.onBoundary(t.corners[2]);
    if (!line_of_sight && !t.at_boundary) continue;
    const Point &a = m_.mesh.vertices[t.corners[0]], &b = m_.mesh.vertices[t.corners[1]], &c = m_.mesh.vertices[t.corners[2]];
    t.normal = (b - a).cross(c - a);
    t.normal_norm = t.normal.norm();
    t.normal_dot_a = t.normal.dot(a);
  }
  double worst = 0;
  const double az = m_.azimuth[w];
  plan.point_fan.clear();
  plan.point_error.clear();
  for (int p : plan.points) {
    int which = -1;
    const double e = pointError(p, plan.fan, az, &which, bound);
    // Only points cut off by a boundary collapse may lie outside every new triangle.
    if (which < 0 && !boundary && !outside_[p]) return kInfinity;
    worst = std::max(worst, e);
    if (worst > bound) return worst;
    plan.point_fan.push_back(which);  // within the bound, e is exact
    plan.point_error.push_back(e);
  }
  worst = std::max(worst, crossingError(plan.fan, w, boundary, az, bound, s));
  if (worst > bound) return worst;
  // The link condition (topology) last: with the fan valid in the parameter plane it holds
  // (an edge from w to a ring vertex outside v's star would be the new edge's own segment),
  // so it is a safety net, and the candidates refused above need not walk w's star.
  return topology_.linkOk(plan.star.ring, w, boundary, s.w_star) ? worst : kInfinity;
}

/// The new boundary edge (from, to) of a boundary collapse, against the stretch of the
/// original boundary it replaces (the boundary only ever loses vertices, in its own order).
/// The parameter plane does not see this error: a boundary edge at constant elevation is
/// straight there, but in 3D it is a chord of the measured arc, cutting into the hole or
/// shadow beside it by the sagitta. The chord stays within e of the original boundary if
/// every original boundary vertex on the way is within e of it (each piece of the chord is
/// then within e of the original edge between the two vertices nearest it).
double CollapseError::boundaryChainError(int from, int to, double bound) const {
  const Point& a = m_.mesh.vertices[from];
  const Point& b = m_.mesh.vertices[to];
  double worst = 0;
  int p = topology_.boundaryNext(from);
  for (std::size_t steps = 0; p != to; ++steps, p = topology_.boundaryNext(p)) {
    if (p < 0 || p == from || steps > m_.vertexCount()) return kInfinity;
    worst = std::max(worst, pointSegmentDistance(m_.mesh.vertices[p], a, b));
    if (worst > bound) return worst;
  }
  return worst;
}

/// The reverse direction. Between original vertices the original surface is linear, so it
/// stays within the bound of a new triangle if its original vertices inside do (the forward
/// check) and so do the points where original edges cross the new triangles' edges. Those
/// crossings are listed exactly by walking the original mesh along each new edge and
/// measured against both triangles sharing the crossed new edge.
double CollapseError::crossingError(const std::vector<FanTriangle>& tris, int w, bool boundary_star, double az, double bound,
                                    MeasureScratch& s) const {
  s.edges.clear();
  s.w_edges.clear();
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const int fan_index = static_cast<int>(i);
    for (int k = 0; k < 3; ++k) {
      const int a = tris[i].corners[k], b = tris[i].corners[(k + 1) % 3];
      // An edge on the star's rim (not at w) also borders an outer triangle the collapse
      // leaves alone: the crossings were checked against it when it was made (an original
      // triangle's edges cross no original edge), so only the fan side is measured. So is
      // an edge at w that only one fan triangle has: one of w's edges, glued to v's.
      if (a != w && b != w) {
        s.edges.push_back(CrossEdge{a, b, fan_index, kNone});
        continue;
      }
      const int x = a == w ? b : a;
      auto twin = std::find_if(s.w_edges.begin(), s.w_edges.end(), [&](const auto& xe) { return xe.first == x; });
      if (twin != s.w_edges.end()) {
        s.edges[static_cast<std::size_t>(twin->second)].right = fan_index;
        continue;
      }
      s.w_edges.emplace_back(x, static_cast<int>(s.edges.size()));
      s.edges.push_back(CrossEdge{a, b, fan_index, kNone});
    }
  }
  // The edges inside the fan are new and the likeliest to fail: they go first, and are all
  // walked: w and the far end of a new edge are not neighbours (the link condition, checked
  // after), and an edge between two vertices that are still there never goes away, so a new
  // edge is not one of the original mesh. (Were it one, its walk would find no crossing: an
  // edge of the original mesh crosses none of its edges.)
  std::partition(s.edges.begin(), s.edges.end(), [](const CrossEdge& e) { return e.right != kNone; });
  auto cross2 = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
  double worst = 0;
  const bool both = o_.bound == DecimationBound::both;
  for (const auto& e : s.edges) {
    if (e.right == kNone) {
      // An edge the mesh already has (on the rim; at w, beside an inner star's two lost
      // triangles: a boundary star's new boundary edge is not one) had every crossing
      // measured when it was made, or has none (an original edge). With the bound both ways
      // that measure does not depend on the triangles on either side (the two surfaces at
      // the crossing, and the original triangles there), so it stands; only along the line
      // of sight, next to the boundary, does the new fan triangle change it.
      const bool existing = (e.a != w && e.b != w) || !boundary_star;
      if (existing && both && !tris[static_cast<std::size_t>(e.left)].at_boundary) continue;
      if (walk_.originalEdge(e.a, e.b)) continue;
    }
    const Eigen::Vector2d A = param(e.a, az), B = param(e.b, az), ab = B - A;
    const bool inside = walk_.crossings(e.a, e.b, az, [&](int p, int q) {
      const Eigen::Vector2d P = param(p, az), d = param(q, az) - P;
      const double denom = cross2(d, ab);
      if (std::abs(denom) < 1e-18) return true;
      const double t = std::clamp(cross2(A - P, ab) / denom, 0.0, 1.0);
      const double u = std::clamp(cross2(A - P, d) / denom, 0.0, 1.0);
      const Point x = m_.mesh.vertices[p] + t * (m_.mesh.vertices[q] - m_.mesh.vertices[p]);
      // The new edge's point at the crossing lies on both triangles: its distance to x bounds
      // theirs from above (and is all the check needs, most of the time).
      const Point y = m_.mesh.vertices[e.a] + u * (m_.mesh.vertices[e.b] - m_.mesh.vertices[e.a]);
      const double to_edge = (y - x).norm();
      const FanTriangle& left = tris[static_cast<std::size_t>(e.left)];
      const FanTriangle* right = e.right != kNone ? &tris[static_cast<std::size_t>(e.right)] : nullptr;
      double dist;
      if (o_.bound == DecimationBound::both) {
        // y bounds the cells of both fan triangles with both original triangles on p-q.
        dist = to_edge <= bound ? to_edge : reverseOnEdge(p, q, y, bound);
        const double range = x.norm();
        for (const FanTriangle* side : {&left, right})
          if (side && side->at_boundary && dist <= bound) dist = std::max(dist, onRay(x, range, *side));
      } else {
        // The original surface at x bounds both triangles on the new edge: each one's region
        // ends there, and linearity only holds with every corner of the overlay checked.
        const double range = x.norm();
        dist = errorAgainst(x, range, left, bound, to_edge);
        if (right && dist <= bound) dist = std::max(dist, errorAgainst(x, range, *right, bound, to_edge));
      }
      worst = std::max(worst, dist);
      return worst <= bound;
    });
    if (!inside) return kInfinity;  // off the original mesh
    if (worst > bound) return worst;
  }
  return worst;
}

/// Error of point x (at `range` from the sensor) against triangle t. Next to the mesh
/// boundary a triangle must also match along the line of sight: there the surface ends, and
/// on grazing terrain a small offset normal to the surface is a large one along it, which
/// would leave the new triangle overhanging the measured surface (the reverse bound).
/// Above `bound`, any value above it may be returned (the caller only refuses).
/// `upper`, when given (>= 0), is x's distance to the point of t at x's own place in the
/// parameter plane (same barycentric coordinates there). With the line-of-sight bound it is
/// the error, never the smaller distance to t: the reverse bound rests on it, as the distance
/// between the two surfaces at one place is linear within each cell of their overlay, so it
/// peaks at a cell corner (an original point, a crossing or a new vertex). The distance to t
/// alone let a decimated surface 1.52 cm from the OS0-128 capture through. Otherwise `upper`
/// within the bound stands in for the point-to-triangle distance (an upper bound of it, so no
/// collapse the exact check refuses is accepted).
double CollapseError::errorAgainst(const Point& x, double range, const FanTriangle& t, double bound, double upper) const {
  auto distance = [&] {
    if (upper >= 0 && upper <= bound) return upper;
    return pointTriangleDistance(x, m_.mesh.vertices[t.corners[0]], m_.mesh.vertices[t.corners[1]], m_.mesh.vertices[t.corners[2]]);
  };
  const bool line_of_sight = o_.bound == DecimationBound::line_of_sight;
  if (!line_of_sight && !t.at_boundary) return distance();
  const double on_ray = onRay(x, range, t);
  if (on_ray > bound) return on_ray;
  if (line_of_sight && upper >= 0) return std::max(upper, on_ray);
  return std::max(distance(), on_ray);
}

/// The distance along the ray through x (at `range` from the sensor) to t's plane, which it
/// meets at range * (n . a) / (n . x) from the sensor; infinity when the ray grazes it.
double CollapseError::onRay(const Point& x, double range, const FanTriangle& t) const {
  const double n_dot_x = t.normal.dot(x);
  if (std::abs(n_dot_x) < 1e-12 * t.normal_norm * range) return kInfinity;
  return range * std::abs(t.normal_dot_a - n_dot_x) / std::abs(n_dot_x);
}

/// The reverse error (DecimationBound::both) at original vertex p, where the new surface is
/// at y: the cells of the overlay that p is a corner of are those of the original triangles
/// around p, and y's distance to each bounds the new surface's from the original over that
/// cell near p (the distance to one triangle is convex, so it peaks at a cell corner).
double CollapseError::reverseAtVertex(int p, const Point& y, double bound) const {
  double worst = 0;
  const Point& a = m_.mesh.vertices[p];
  walk_.forEachTriangleAt(p, [&](int next, int prev) {
    if (worst <= bound) worst = std::max(worst, pointTriangleDistance(y, a, m_.mesh.vertices[next], m_.mesh.vertices[prev]));
  });
  return worst;
}

/// The same where a new edge crosses original edge p-q at y: the cells are those of the
/// original triangles on p-q.
double CollapseError::reverseOnEdge(int p, int q, const Point& y, double bound) const {
  double worst = 0;
  const Point &a = m_.mesh.vertices[p], &b = m_.mesh.vertices[q];
  walk_.forEachTriangleOnEdge(p, q, [&](int r) {
    if (worst <= bound) worst = std::max(worst, pointTriangleDistance(y, a, b, m_.mesh.vertices[r]));
  });
  return worst;
}

/// Error of point p against the fan triangle covering it in the parameter plane, given its
/// point at p's place there (see errorAgainst); against the nearest fan triangle when none
/// covers it, as for points of a boundary sliver.
double CollapseError::pointError(int p, const std::vector<FanTriangle>& tris, double az, int* which, double bound) const {
  const Eigen::Vector2d q = param(p, az);
  const Point& x = m_.mesh.vertices[p];
  const double range = x.norm();
  int best = -1;
  double best_d = kInfinity;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const FanTriangle& t = tris[i];
    const double l0 = orient2d(t.b, t.c, q) * t.inv_area, l1 = orient2d(t.c, t.a, q) * t.inv_area, l2 = 1 - l0 - l1;
    if (l0 >= -1e-9 && l1 >= -1e-9 && l2 >= -1e-9) {
      if (which) *which = static_cast<int>(i);
      const Point here = l0 * m_.mesh.vertices[t.corners[0]] + l1 * m_.mesh.vertices[t.corners[1]] + l2 * m_.mesh.vertices[t.corners[2]];
      const double upper = (here - x).norm();
      const double e = errorAgainst(x, range, tris[i], bound, upper);  // forward (+ along the ray at the boundary)
      if (o_.bound != DecimationBound::both || upper <= bound || e > bound) return e;
      return std::max(e, reverseAtVertex(p, here, bound));
    }
  }
  for (std::size_t i = 0; i < tris.size(); ++i) {
    const double d = errorAgainst(x, range, tris[i]);
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  if (which) *which = -1 - best;  // covered by none: the nearest, encoded negative
  return best_d;
}

}  // namespace itmnav::terrain::detail
