#include "itmnav/planning/corridor.h"

#include <algorithm>
#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/core/planar.h"

namespace itmnav::planning {
namespace {

bool sameXy(const Point& a, const Point& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()) < 1e-9; }

/// A point on the path and the corridor cells [lo, hi] around it.
struct Station {
  Point p;
  int lo, hi;
};

class SegmentCheck {
 public:
  SegmentCheck(const terrain::Itm& itm, const ClearanceMap& clearance, const std::vector<int>& cells, double half_width)
      : itm_(itm), clearance_(clearance), cells_(cells), half_width_(half_width) {}
  bool operator()(const Station& a, const Station& b) const {
    const int lo = std::min(a.lo, b.lo), hi = std::max(a.hi, b.hi);
    const std::vector<int> span(cells_.begin() + lo, cells_.begin() + hi + 1);
    return segmentInsideCells(itm_, a.p, b.p, span, 1e-7) && clearance_.clear(a.p, b.p, half_width_);
  }

 private:
  const terrain::Itm& itm_;
  const ClearanceMap& clearance_;
  const std::vector<int>& cells_;
  double half_width_;
};

/// Start, the centroids joined through the midpoints of the shared edges, goal.
std::vector<Station> rawStations(const terrain::Itm& itm, const std::vector<int>& cells, const Point& start,
                                 const Point& goal) {
  const int n = static_cast<int>(cells.size());
  std::vector<Station> s{{start, 0, 0}};
  for (int k = 0; k < n; ++k) {
    if (k > 0) s.push_back({portalMidpoint(itm, cells[k - 1], cells[k]), k - 1, k});
    s.push_back({itm.centroid[cells[k]], k, k});
  }
  s.push_back({goal, n - 1, n - 1});
  return s;
}

/// Paper §5: from each kept point, drop the following ones while the straight segment to the
/// next stays valid; restart from the first that cannot be dropped.
std::vector<Station> greedy(const std::vector<Station>& raw, const SegmentCheck& valid) {
  std::vector<Station> out{raw.front()};
  std::size_t a = 0;
  while (a + 1 < raw.size()) {
    std::size_t b = a + 1;
    while (b + 1 < raw.size() && valid(raw[a], raw[b + 1])) ++b;
    out.push_back(raw[b]);
    a = b;
  }
  return out;
}

/// The first point from `end` towards `other`, no further than the midpoint, with the clearance.
Point pullInside(const ClearanceMap& clearance, const Point& end, const Point& other, double half_width) {
  const double len = std::hypot(other.x() - end.x(), other.y() - end.y());
  if (len <= 0) return end;
  const int steps = std::max(1, static_cast<int>(std::ceil(0.5 * len / 0.02)));
  for (int s = 1; s < steps; ++s) {
    const Point p = end + (0.5 * s / steps) * (other - end);
    if (clearance.clear(p, p, half_width * 1.001)) return p;
  }
  return 0.5 * (end + other);
}

/// The shared edges as (left, right) seen travelling along the path, narrowed by half the
/// width at vertices that end a hard edge; the start and goal as degenerate portals.
std::vector<std::array<Station, 2>> portals(const terrain::Itm& itm, const ClearanceMap& clearance,
                                            const std::vector<int>& cells, const Point& start, const Point& goal,
                                            double half_width) {
  const int n = static_cast<int>(cells.size());
  std::vector<std::array<Station, 2>> out{{Station{start, 0, 0}, Station{start, 0, 0}}};
  for (int k = 1; k < n; ++k) {
    const int i = cells[k - 1], j = cells[k];
    int u = -1, v = -1;
    for (int e = 0; e < 3; ++e)
      if (itm.neighbours[i][e] == j) {
        u = itm.mesh.triangles[i][e];
        v = itm.mesh.triangles[i][(e + 1) % 3];
      }
    if (u < 0) throw InvalidArgument("corridorPath: consecutive cells do not share an edge");
    Point l = itm.mesh.vertices[u], r = itm.mesh.vertices[v];
    if (cross2(itm.centroid[i], itm.centroid[j], l) < cross2(itm.centroid[i], itm.centroid[j], r)) {
      std::swap(l, r);
      std::swap(u, v);
    }
    const Point l2 = clearance.hardVertex(u) ? pullInside(clearance, l, r, half_width) : l;
    const Point r2 = clearance.hardVertex(v) ? pullInside(clearance, r, l, half_width) : r;
    out.push_back({Station{l2, k - 1, k}, Station{r2, k - 1, k}});
  }
  out.push_back({Station{goal, n - 1, n - 1}, Station{goal, n - 1, n - 1}});
  return out;
}

/// String pulling through the portals (the "simple stupid funnel"), in the xy-plane.
std::vector<Station> funnel(const std::vector<std::array<Station, 2>>& portal) {
  std::vector<Station> out{portal[0][0]};
  Station apex = portal[0][0], left = portal[0][0], right = portal[0][1];
  std::size_t apex_i = 0, left_i = 0, right_i = 0;
  for (std::size_t i = 1; i < portal.size(); ++i) {
    const Station &l = portal[i][0], &r = portal[i][1];
    // Right side: tighten when r is left of apex->right; crossing the left leg makes it the apex.
    if (cross2(apex.p, right.p, r.p) >= 0) {
      if (sameXy(apex.p, right.p) || cross2(apex.p, left.p, r.p) < 0) {
        right = r;
        right_i = i;
      } else {
        out.push_back(left);
        apex = left;
        apex_i = left_i;
        right = left = apex;
        right_i = left_i = apex_i;
        i = apex_i;
        continue;
      }
    }
    if (cross2(apex.p, left.p, l.p) <= 0) {
      if (sameXy(apex.p, left.p) || cross2(apex.p, right.p, l.p) > 0) {
        left = l;
        left_i = i;
      } else {
        out.push_back(right);
        apex = right;
        apex_i = right_i;
        right = left = apex;
        right_i = left_i = apex_i;
        i = apex_i;
        continue;
      }
    }
  }
  if (!sameXy(out.back().p, portal.back()[0].p)) out.push_back(portal.back()[0]);
  return out;
}

std::vector<Point> pointsOf(const std::vector<Station>& s) {
  std::vector<Point> out;
  for (const auto& st : s)
    if (out.empty() || (out.back() - st.p).norm() > 1e-9) out.push_back(st.p);
  return out;
}

}  // namespace

Smoothing parseSmoothing(const std::string& name) {
  if (name == "none") return Smoothing::none;
  if (name == "greedy") return Smoothing::greedy;
  if (name == "funnel") return Smoothing::funnel;
  throw InvalidArgument("smoothing '" + name + "': expected none, greedy or funnel");
}

const char* smoothingName(Smoothing s) {
  switch (s) {
    case Smoothing::none: return "none";
    case Smoothing::greedy: return "greedy";
    case Smoothing::funnel: return "funnel";
  }
  return "?";
}

CorridorPath corridorPath(const terrain::Itm& itm, const ClearanceMap& clearance, const std::vector<int>& cells,
                          const Point& start, const Point& goal, double half_width, Smoothing smoothing) {
  if (cells.empty()) throw InvalidArgument("corridorPath: empty corridor");
  const SegmentCheck valid(itm, clearance, cells, half_width);
  const std::vector<Station> raw = rawStations(itm, cells, start, goal);
  CorridorPath out;
  if (smoothing == Smoothing::funnel) {
    const std::vector<Station> pulled = funnel(portals(itm, clearance, cells, start, goal, half_width));
    bool ok = true;
    for (std::size_t k = 1; k < pulled.size() && ok; ++k) ok = valid(pulled[k - 1], pulled[k]);
    if (ok) {
      out.points = pointsOf(pulled);
      out.used = Smoothing::funnel;
      return out;
    }
    smoothing = Smoothing::greedy;
  }
  if (smoothing == Smoothing::greedy) {
    out.points = pointsOf(greedy(raw, valid));
    out.used = Smoothing::greedy;
    return out;
  }
  out.points = pointsOf(raw);
  return out;
}

std::vector<Point> catmullRom(const std::vector<Point>& input, double spacing) {
  std::vector<Point> p;
  for (const Point& q : input)
    if (p.empty() || (p.back() - q).norm() > 1e-9) p.push_back(q);
  if (p.size() < 2 || spacing <= 0) return p;
  // Control points every `spacing` along the straight segments, corners kept: the spline
  // then rounds each corner within about half a spacing instead of bulging between distant
  // way-points (up to 0.7 m on a funnel path, measured), which could skim an obstacle.
  std::vector<Point> dense{p.front()};
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const int parts = std::max(1, static_cast<int>(std::ceil((p[i + 1] - p[i]).norm() / spacing - 1e-9)));
    for (int k = 1; k <= parts; ++k) dense.push_back(p[i] + (p[i + 1] - p[i]) * (double(k) / parts));
  }
  p.swap(dense);
  // Dense samples of the centripetal spline (knots spaced by sqrt of chord length: no cusps or
  // self-intersections within a segment), then resampled at equal arc length.
  std::vector<Point> curve{p.front()};
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Point p1 = p[i], p2 = p[i + 1];
    const Point p0 = i > 0 ? p[i - 1] : Point(2 * p1 - p2);
    const Point p3 = i + 2 < p.size() ? p[i + 2] : Point(2 * p2 - p1);
    auto knot = [](const Point& a, const Point& b) { return std::max(1e-9, std::sqrt((b - a).norm())); };
    const double t0 = 0, t1 = knot(p0, p1), t2 = t1 + knot(p1, p2), t3 = t2 + knot(p2, p3);
    const int steps = std::max(4, static_cast<int>(std::ceil((p2 - p1).norm() / (spacing / 10))));
    for (int s = 1; s <= steps; ++s) {
      const double t = t1 + (t2 - t1) * s / steps;
      const Point a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1;
      const Point a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2;
      const Point a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3;
      const Point b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2;
      const Point b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3;
      curve.push_back((t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2);
    }
  }
  std::vector<Point> out{curve.front()};
  double carried = 0;
  for (std::size_t i = 1; i < curve.size(); ++i) {
    const Vector seg = curve[i] - curve[i - 1];
    double len = seg.norm(), used = 0;
    while (carried + (len - used) >= spacing) {
      used += spacing - carried;
      out.push_back(curve[i - 1] + seg * (used / len));
      carried = 0;
    }
    carried += len - used;
  }
  if ((out.back() - curve.back()).norm() > 1e-6) {
    if ((out.back() - curve.back()).norm() < 0.25 * spacing && out.size() > 1) out.back() = curve.back();
    else out.push_back(curve.back());
  }
  return out;
}

std::vector<Point> clearSpline(const ClearanceMap& map, const std::vector<Point>& waypoints, double spacing, double clearance) {
  auto keeps = [&](const std::vector<Point>& path) {
    for (std::size_t k = 1; k < path.size(); ++k)
      if (map.clearance(path[k - 1], path[k], clearance, clearance) < clearance - 1e-9) return false;
    return true;
  };
  for (double s = spacing, tries = 0; tries < 3; s /= 2, ++tries) {
    std::vector<Point> spline = catmullRom(waypoints, s);
    if (keeps(spline)) return spline;  // sampled every s: denser where a corner needed it
  }
  // The polyline, sampled every `spacing` along its straight pieces (corners kept).
  std::vector<Point> out;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const double len = (waypoints[i + 1] - waypoints[i]).norm();
    const int parts = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    for (int k = 0; k < parts; ++k) out.push_back(waypoints[i] + (waypoints[i + 1] - waypoints[i]) * (double(k) / parts));
  }
  if (!waypoints.empty()) out.push_back(waypoints.back());
  return out;
}

}  // namespace itmnav::planning
