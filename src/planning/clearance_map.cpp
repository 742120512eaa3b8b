#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "itmnav/core/planar.h"
#include "itmnav/planning/corridor.h"

namespace itmnav::planning {
namespace {

bool segmentsCrossXy(const Point& a, const Point& b, const Point& c, const Point& d) {
  const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a), d4 = cross2(c, d, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

double segmentSegmentXy(const Point& a, const Point& b, const Point& c, const Point& d) {
  if (segmentsCrossXy(a, b, c, d)) return 0;
  return std::min({pointSegmentXy(a, c, d), pointSegmentXy(b, c, d), pointSegmentXy(c, a, b), pointSegmentXy(d, a, b)});
}

}  // namespace

ClearanceMap::ClearanceMap(const terrain::Itm& itm, const RoverModel& rover)
    : hard_vertex_(itm.mesh.vertices.size(), 0) {
  const double wall_slope = rover.hard_cell_slope_deg * M_PI / 180;
  auto wall = [&](int t) { return itm.slope[t] > wall_slope && itm.area[t] >= rover.wall_min_area_m2; };
  std::vector<std::array<int, 2>> rim, walls;  // mesh-boundary edges; edges onto a wall cell
  for (std::size_t t = 0; t < itm.cellCount(); ++t) {
    if (wall(static_cast<int>(t))) continue;  // the inside of a wall is not an edge anyone reaches
    const auto& tri = itm.mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int nb = itm.neighbours[t][k];
      if (nb < 0) rim.push_back({tri[k], tri[(k + 1) % 3]});
      else if (wall(nb)) walls.push_back({tri[k], tri[(k + 1) % 3]});
    }
  }
  // Boundary loops: a hole smaller than min_hole_m across is speckle, not unseen terrain.
  std::vector<int> root(itm.mesh.vertices.size());
  for (std::size_t v = 0; v < root.size(); ++v) root[v] = static_cast<int>(v);
  auto find = [&](int v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  for (const auto& e : rim) root[find(e[0])] = find(e[1]);
  std::unordered_map<int, Bounds> loop_box;
  for (const auto& e : rim)
    for (int v : e) loop_box[find(v)].add(itm.mesh.vertices[v]);
  Bounds box;
  auto keep = [&](const std::array<int, 2>& e, int loop) {
    edges_.push_back({itm.mesh.vertices[e[0]], itm.mesh.vertices[e[1]]});
    edge_loop_.push_back(loop);
    for (int v : e) {
      hard_vertex_[v] = 1;
      box.add(itm.mesh.vertices[v]);
    }
  };
  for (const auto& e : rim) {
    const Bounds& b = loop_box[find(e[0])];
    if (std::hypot(b.max.x() - b.min.x(), b.max.y() - b.min.y()) >= rover.min_hole_m) keep(e, find(e[0]));
  }
  for (const auto& e : walls) keep(e, kNoLoop);
  if (edges_.empty()) return;
  // Bins of half the rover's width: a query meets only the edges near it and few empty bins
  // (DESIGN.md, "Clearance bins"); at most ~1M bins over the map.
  const double area = std::max(1e-6, (box.max.x() - box.min.x()) * (box.max.y() - box.min.y()));
  const XyGrid grid = XyGrid::covering(box, std::max({rover.halfWidth(), std::sqrt(area / 1e6), 1e-3}));
  index_ = XyBinIndex(grid, edges_.size(), [&](std::size_t e) {
    Bounds b;
    b.add(edges_[e][0]);
    b.add(edges_[e][1]);
    return b;
  });
}

int ClearanceMap::loopNear(const Point& p, double limit) const {
  int nearest = -1;
  clearance(p, p, limit, 0, kNoLoop, &nearest);
  return nearest >= 0 ? edge_loop_[nearest] : kNoLoop;
}

double ClearanceMap::clearance(const Point& a, const Point& b, double limit, double stop_below, int ignored_loop,
                               int* nearest_edge) const {
  if (edges_.empty()) return limit;
  const double qx0 = std::min(a.x(), b.x()), qx1 = std::max(a.x(), b.x());
  const double qy0 = std::min(a.y(), b.y()), qy1 = std::max(a.y(), b.y());
  const bool point = qx0 == qx1 && qy0 == qy1;
  double best = limit;
  // One bin's edges; false once the answer is known.
  const XyGrid& g = index_.grid();
  auto scan = [&](int i, int j) {
    const int bin = g.index(i, j);
    for (const int* item = index_.begin(bin); item != index_.end(bin); ++item) {
      if (ignored_loop != kNoLoop && edge_loop_[*item] == ignored_loop) continue;
      const auto& e = edges_[*item];
      // The gap between the two boxes bounds the distance from below.
      const double dx = std::max({0.0, std::min(e[0].x(), e[1].x()) - qx1, qx0 - std::max(e[0].x(), e[1].x())});
      const double dy = std::max({0.0, std::min(e[0].y(), e[1].y()) - qy1, qy0 - std::max(e[0].y(), e[1].y())});
      if (dx * dx + dy * dy >= best * best) continue;
      const double d = point ? pointSegmentXy(a, e[0], e[1]) : segmentSegmentXy(a, b, e[0], e[1]);
      if (d < best) {
        best = d;
        if (nearest_edge) *nearest_edge = *item;
      }
      if (best == 0 || best < stop_below) return false;
    }
    return true;
  };
  if (point) {
    // Nearest bins first, ring by ring: a blocked point usually stops in its own bin, and the
    // search ends once the next ring lies farther than the nearest edge found.
    const int ci = g.column(a.x()), cj = g.row(a.y());
    const int rings = static_cast<int>(std::ceil(limit / g.bin)) + 1;
    for (int k = 0; k <= rings; ++k) {
      if (best <= (k - 1) * g.bin) break;
      if (!g.forRing(ci, cj, k, scan)) return best;
    }
    return best;
  }
  const int i0 = std::max(0, g.column(qx0 - limit)), i1 = std::min(g.nx - 1, g.column(qx1 + limit));
  const int j0 = std::max(0, g.row(qy0 - limit)), j1 = std::min(g.ny - 1, g.row(qy1 + limit));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (!scan(i, j)) return best;
  return best;
}

double ClearanceMap::binClearance(double x, double y, double limit) const {
  if (edges_.empty()) return limit;
  const XyGrid& g = index_.grid();
  const int i = g.column(x), j = g.row(y);
  if (!g.contains(i, j)) return clearance(Point(x, y, 0), Point(x, y, 0), limit);
  if (bin_clearance_.empty()) bin_clearance_.assign(g.size(), std::nan(""));
  double& cached = bin_clearance_[static_cast<std::size_t>(g.index(i, j))];
  if (std::isnan(cached)) {
    // Distance from the bin's centre, less its half diagonal: a bound for every point inside.
    // No edge within reach gives the limit itself (subtracting the half diagonal back could
    // round below it, and a caller asking for `limit` would then never be answered here).
    const Point c(g.x0 + (i + 0.5) * g.bin, g.y0 + (j + 0.5) * g.bin, 0);
    const double half_diagonal = g.bin * M_SQRT1_2;
    const double reach = limit + half_diagonal, d = clearance(c, c, reach);
    cached = d >= reach ? limit : std::max(0.0, d - half_diagonal);
  }
  return cached;
}

bool segmentInsideCells(const terrain::Itm& itm, const Point& a, const Point& b, const std::vector<int>& cells,
                        double eps) {
  const double len = std::hypot(b.x() - a.x(), b.y() - a.y());
  const double teps = len > 0 ? eps / len : 0;
  std::vector<std::pair<double, double>> spans;
  for (int c : cells) {
    const auto& tri = itm.mesh.triangles[c];
    const Point &p = itm.mesh.vertices[tri[0]], &q = itm.mesh.vertices[tri[1]], &r = itm.mesh.vertices[tri[2]];
    const double s = cross2(p, q, r);
    if (std::abs(s) < 1e-14) continue;  // vertical in xy: covers nothing
    const double sign = s > 0 ? 1 : -1;
    double lo = 0, hi = 1;
    const Point* v[3] = {&p, &q, &r};
    for (int k = 0; k < 3 && lo <= hi; ++k) {
      const Point &u = *v[k], &w = *v[(k + 1) % 3];
      const double el = std::hypot(w.x() - u.x(), w.y() - u.y());
      // Signed distance (inside positive) of a + t (b - a) to the edge line, plus eps.
      const double f0 = sign * cross2(u, w, a) / el + eps, f1 = sign * cross2(u, w, b) / el + eps;
      if (f0 < 0 && f1 < 0) { lo = 2; break; }
      if (f0 >= 0 && f1 >= 0) continue;
      const double t = f0 / (f0 - f1);
      if (f0 < 0) lo = std::max(lo, t); else hi = std::min(hi, t);
    }
    if (lo <= hi) spans.emplace_back(lo, hi);
  }
  if (spans.empty()) return false;
  std::sort(spans.begin(), spans.end());
  double reach = 0;
  for (const auto& [lo, hi] : spans) {
    if (lo > reach + teps) return false;
    reach = std::max(reach, hi);
  }
  return reach >= 1 - teps;
}

Point portalMidpoint(const terrain::Itm& itm, int i, int j) {
  for (int k = 0; k < 3; ++k)
    if (itm.neighbours[i][k] == j) {
      const auto& tri = itm.mesh.triangles[i];
      return 0.5 * (itm.mesh.vertices[tri[k]] + itm.mesh.vertices[tri[(k + 1) % 3]]);
    }
  return 0.5 * (itm.centroid[i] + itm.centroid[j]);
}

}  // namespace itmnav::planning
