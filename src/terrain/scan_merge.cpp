#include "itmnav/terrain/scan_merge.h"

#include <chrono>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/core/planar.h"
#include "itmnav/terrain/delaunay_2d.h"
#include "itmnav/terrain/xy_coverage.h"
#include "vertex_corners.h"

namespace itmnav::terrain {
namespace {

/// Height of the merged mesh's frame above the highest point: its "rays" then run within a
/// degree of the vertical over 17 m either way, and a distance along them is a height difference.
constexpr double kViewHeightM = 1000;

/// Share of a triangle's area left uncovered that is taken as rounding.
constexpr double kUnseenTolerance = 1e-8;

/// Rounds of splitting the outline's edges that the triangulation still misses, after those
/// that other points encroach upon were split.
constexpr int kConformRounds = 3;

struct KeptPoints {
  std::vector<Point> points;
  std::vector<int> source;
  std::vector<int> vertex;  ///< its index in its source's mesh; -1 for a point put on an outline edge
  /// Boundary edges of the scans' meshes between two kept points: the edges of the ground seen
  /// that the triangulation should follow.
  std::vector<std::array<int, 2>> outline;
};

/// The edges of `m` that only one triangle has.
std::vector<std::array<int, 2>> boundaryEdges(const TriangleMesh& m) {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * m.triangles.size());
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(std::min(t[k], t[(k + 1) % 3])), b = static_cast<std::uint32_t>(std::max(t[k], t[(k + 1) % 3]));
      keys.push_back(std::uint64_t(a) << 32 | b);
    }
  std::sort(keys.begin(), keys.end());
  std::vector<std::array<int, 2>> out;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i == 1) out.push_back({static_cast<int>(keys[i] >> 32), static_cast<int>(keys[i] & 0xffffffffu)});
    i = j;
  }
  return out;
}

/// Every source's vertices that are not on ground a scan with a nearer sensor also saw.
KeptPoints keptPoints(const std::vector<TriangleMesh>& placed, const std::vector<XyCoverage>& coverage,
                      const std::vector<Point>& sensors, MergeStats& stats) {
  KeptPoints out;
  for (std::size_t s = 0; s < placed.size(); ++s) {
    const TriangleMesh& m = placed[s];
    std::vector<char> used(m.vertices.size(), 0);
    for (const Triangle& t : m.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
    std::vector<char> keep(m.vertices.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.vertices.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v < r.end(); ++v) {
        if (!used[v]) continue;
        const Point& p = m.vertices[v];
        const double own = xyDistance(p, sensors[s]);
        bool taken = false;
        for (std::size_t t = 0; t < placed.size() && !taken; ++t) {
          if (t == s) continue;
          const double other = xyDistance(p, sensors[t]);
          if ((other < own || (other == own && t < s)) && coverage[t].covers(p)) taken = true;
        }
        keep[v] = !taken;
      }
    });
    MergeSourceStats& st = stats.sources[s];
    std::vector<int> index(m.vertices.size(), -1);
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
      st.points += used[v];
      if (!keep[v]) continue;
      ++st.points_kept;
      index[v] = static_cast<int>(out.points.size());
      out.points.push_back(m.vertices[v]);
      out.source.push_back(static_cast<int>(s));
      out.vertex.push_back(static_cast<int>(v));
    }
    for (const auto& e : boundaryEdges(m))
      if (index[e[0]] >= 0 && index[e[1]] >= 0) out.outline.push_back({index[e[0]], index[e[1]]});
  }
  return out;
}

/// Splits every outline edge whose diametral circle holds another kept point (an encroached
/// edge, which the Delaunay triangulation may miss; one whose circle is empty is always in it)
/// at its midpoint, recursively, down to 16 quanta. The midpoints are not checked against each
/// other: conformingDelaunay's rounds catch what they spoil.
void splitEncroachedEdges(KeptPoints& kept, double quantum, std::size_t& inserted) {
  if (kept.outline.empty()) return;
  Bounds box;
  for (const Point& p : kept.points) box.add(p);
  const std::size_t n = kept.points.size();
  const double bin = std::max(4 * quantum, std::sqrt((box.max.x() - box.min.x()) * (box.max.y() - box.min.y()) / double(n)) * 2);
  const XyBinIndex bins(XyGrid::covering(box, bin), n, [&](std::size_t i) {
    Bounds b;
    b.add(kept.points[i]);
    return b;
  });
  const std::vector<Point> original = kept.points;
  std::vector<std::array<int, 2>> out, stack(kept.outline.rbegin(), kept.outline.rend());
  while (!stack.empty()) {
    const int a = stack.back()[0], b = stack.back()[1];  // (no structured binding: lambdas below use them)
    stack.pop_back();
    const Point pa = kept.points[static_cast<std::size_t>(a)], pb = kept.points[static_cast<std::size_t>(b)];
    const Point centre = 0.5 * (pa + pb);
    const double r2 = 0.25 * (pb - pa).head<2>().squaredNorm();
    bool hit = false;
    if (r2 > 64 * quantum * quantum) {
      const double r = std::sqrt(r2);
      const XyGrid& g = bins.grid();
      g.forRange(centre.x() - r, centre.y() - r, centre.x() + r, centre.y() + r, [&](int i, int j) {
        if (hit) return;
        const int cell = g.index(i, j);
        for (const int* k = bins.begin(cell); k != bins.end(cell) && !hit; ++k)
          if (*k != a && *k != b && (original[static_cast<std::size_t>(*k)] - centre).head<2>().squaredNorm() < r2 * (1 - 1e-9)) hit = true;
      });
    }
    if (!hit) {
      out.push_back({a, b});
      continue;
    }
    const int m = static_cast<int>(kept.points.size());
    kept.points.push_back(centre);
    kept.source.push_back(kept.source[static_cast<std::size_t>(a)]);
    kept.vertex.push_back(-1);
    ++inserted;
    stack.push_back({m, b});
    stack.push_back({a, m});
  }
  kept.outline.swap(out);
}

/// The kept points' Delaunay triangulation in x, y, made to follow the outline: an outline
/// edge it misses is split at its midpoint (a point of that scan's surface) and the points
/// triangulated again, for a few rounds (a conforming Delaunay triangulation, as far as it
/// gets). Without it, triangles from one scan's edge to another's straddle ground neither saw
/// and are dropped, taking seen ground with them.
Delaunay2dResult conformingDelaunay(KeptPoints& kept, double quantum, std::size_t& inserted) {
  splitEncroachedEdges(kept, quantum, inserted);
  std::vector<std::array<int, 2>> segments = kept.outline;
  for (int round = 0;; ++round) {
    std::vector<Eigen::Vector2d> xy(kept.points.size());
    for (std::size_t i = 0; i < xy.size(); ++i) xy[i] = kept.points[i].head<2>();
    Delaunay2dResult dt = delaunay2d(xy, quantum);
    if (round == kConformRounds) return dt;
    // "Is a-b an edge": among a's corners, linear to build, where sorting the edges took a
    // third of the merge.
    const detail::VertexCorners corners(kept.points.size(), dt.triangles);
    auto isEdge = [&](int a, int b) {
      for (int c = corners.first[static_cast<std::size_t>(a)]; c < corners.first[static_cast<std::size_t>(a) + 1]; ++c) {
        const detail::VertexCorners::Corner& corner = corners.around[static_cast<std::size_t>(c)];
        if (corner.next == b || corner.prev == b) return true;
      }
      return false;
    };
    auto canonical = [&](int v) { return dt.duplicate_of[static_cast<std::size_t>(v)] >= 0 ? dt.duplicate_of[static_cast<std::size_t>(v)] : v; };
    std::vector<std::array<int, 2>> next;
    bool split = false;
    for (const auto& seg : segments) {
      const int a = canonical(seg[0]), b = canonical(seg[1]);
      if (a == b) continue;
      if (isEdge(a, b) ||
          xyDistance(kept.points[static_cast<std::size_t>(a)], kept.points[static_cast<std::size_t>(b)]) < 16 * quantum) {
        next.push_back({a, b});
        continue;
      }
      const int m = static_cast<int>(kept.points.size());
      kept.points.push_back(0.5 * (kept.points[static_cast<std::size_t>(a)] + kept.points[static_cast<std::size_t>(b)]));
      kept.source.push_back(kept.source[static_cast<std::size_t>(a)]);
      kept.vertex.push_back(-1);
      ++inserted;
      next.push_back({a, m});
      next.push_back({m, b});
      split = true;
    }
    if (!split) return dt;
    segments.swap(next);
  }
}

/// The kept points under the triangles as a mesh whose parameter plane is x, y, seen from a
/// frame kViewHeightM above them.
PolarMesh topDownMesh(const KeptPoints& kept, std::vector<Triangle> triangles) {
  Bounds box;
  for (const Point& p : kept.points) box.add(p);
  const Point origin((box.min.x() + box.max.x()) / 2, (box.min.y() + box.max.y()) / 2, box.max.z() + kViewHeightM);
  PolarMesh all;
  const std::size_t n = kept.points.size();
  all.mesh.vertices.resize(n);
  all.azimuth.resize(n);
  all.elevation.resize(n);
  all.range.resize(n);
  all.sample.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = kept.points[i];
    all.mesh.vertices[i] = p - origin;
    all.azimuth[i] = (p.x() - box.min.x()) / kViewHeightM;
    all.elevation[i] = (p.y() - box.min.y()) / kViewHeightM;
    all.range[i] = (p - origin).norm();
    all.sample[i] = static_cast<int>(i);
  }
  all.sensor_pose = Pose::Identity();
  all.sensor_pose.translation() = origin;
  return withTriangles(all, std::move(triangles));
}

}  // namespace

MergeSource cropSource(const MergeSource& source, const Point& centre, double radius) {
  const TriangleMesh& mesh = source.mesh;
  std::vector<char> near(mesh.vertices.size(), 0);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) near[v] = xyDistance(source.pose * mesh.vertices[v], centre) <= radius;
  MergeSource out{TriangleMesh{}, source.pose};
  std::vector<int> index(mesh.vertices.size(), -1);
  for (const Triangle& t : mesh.triangles) {
    if (!near[static_cast<std::size_t>(t[0])] && !near[static_cast<std::size_t>(t[1])] && !near[static_cast<std::size_t>(t[2])]) continue;
    Triangle kept;
    for (int k = 0; k < 3; ++k) {
      int& i = index[static_cast<std::size_t>(t[k])];
      if (i < 0) {
        i = static_cast<int>(out.mesh.vertices.size());
        out.mesh.vertices.push_back(mesh.vertices[static_cast<std::size_t>(t[k])]);
      }
      kept[k] = i;
    }
    out.mesh.triangles.push_back(kept);
  }
  return out;
}

MergeResult mergeScans(const std::vector<MergeSource>& sources, const MergeOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (sources.empty()) throw InvalidArgument("merge: no scan to merge");
  if (!(o.quantum_m > 0)) throw InvalidArgument("merge: quantum_m must be > 0");
  MergeResult r;
  MergeStats& st = r.stats;
  st.sources.resize(sources.size());
  std::vector<TriangleMesh> placed(sources.size());
  std::vector<XyCoverage> coverage(sources.size());
  std::vector<Point> sensors(sources.size());
  tbb::parallel_for(std::size_t(0), sources.size(), [&](std::size_t s) {
    placed[s] = transformed(sources[s].mesh, sources[s].pose);
    coverage[s] = XyCoverage(placed[s]);
    sensors[s] = sources[s].pose.translation();
  });
  KeptPoints kept = keptPoints(placed, coverage, sensors, st);

  const Delaunay2dResult dt = conformingDelaunay(kept, o.quantum_m, st.points_inserted);
  st.points = kept.points.size();
  for (int d : dt.duplicate_of) st.duplicates += d >= 0;
  st.triangles_delaunay = dt.triangles.size();

  // A triangle stays when the scans' ground together holds all of it (up to rounding).
  // One that is a triangle of a scan's own mesh does (most, near a sensor: there its points are
  // kept); the others are clipped against the scans' ground, the scan of the first corner asked
  // first: it mostly covers all of it.
  std::vector<detail::VertexCorners> corners;
  corners.reserve(placed.size());
  for (const TriangleMesh& m : placed) corners.emplace_back(m.vertices.size(), m.triangles);
  auto sourceTriangle = [&](const Triangle& x) {
    const int s = kept.source[static_cast<std::size_t>(x[0])];
    const int u = kept.vertex[static_cast<std::size_t>(x[0])], v = kept.vertex[static_cast<std::size_t>(x[1])],
              w = kept.vertex[static_cast<std::size_t>(x[2])];
    if (u < 0 || v < 0 || w < 0 || kept.source[static_cast<std::size_t>(x[1])] != s || kept.source[static_cast<std::size_t>(x[2])] != s) return false;
    const detail::VertexCorners& vc = corners[static_cast<std::size_t>(s)];
    for (int c = vc.first[static_cast<std::size_t>(u)]; c < vc.first[static_cast<std::size_t>(u) + 1]; ++c) {
      const detail::VertexCorners::Corner& k = vc.around[static_cast<std::size_t>(c)];
      if ((k.next == v && k.prev == w) || (k.next == w && k.prev == v)) return true;
    }
    return false;
  };
  std::vector<char> seen(dt.triangles.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, dt.triangles.size()), [&](const tbb::blocked_range<std::size_t>& rg) {
    std::vector<const XyCoverage*> ground(coverage.size());
    for (std::size_t t = rg.begin(); t < rg.end(); ++t) {
      if (sourceTriangle(dt.triangles[t])) {
        seen[t] = 1;
        continue;
      }
      const int first = kept.source[static_cast<std::size_t>(dt.triangles[t][0])];
      ground[0] = &coverage[static_cast<std::size_t>(first)];
      for (std::size_t k = 0, g = 1; k < coverage.size(); ++k)
        if (static_cast<int>(k) != first) ground[g++] = &coverage[k];
      const Triangle& x = dt.triangles[t];
      const Point &a = kept.points[x[0]], &b = kept.points[x[1]], &c = kept.points[x[2]];
      const double area = 0.5 * std::abs(cross2(a, b, c));
      seen[t] = uncoveredArea(ground, a, b, c) <= kUnseenTolerance * area + 1e-10;
    }
  });
  std::vector<Triangle> triangles;
  triangles.reserve(dt.triangles.size());
  for (std::size_t t = 0; t < dt.triangles.size(); ++t)
    if (seen[t]) triangles.push_back(dt.triangles[t]);  // counter-clockwise from above: normals up, to the frame above
  st.triangles_unseen = dt.triangles.size() - triangles.size();
  st.triangles_filtered = triangles.size();

  r.filtered = topDownMesh(kept, std::move(triangles));
  if (o.decimate && r.filtered.triangleCount() > 0) r.merged = decimate(r.filtered, o.decimation, &st.decimation);
  else r.merged = r.filtered;
  r.source.resize(r.merged.vertexCount());
  for (std::size_t v = 0; v < r.source.size(); ++v) {
    r.source[v] = kept.source[static_cast<std::size_t>(r.merged.sample[v])];
    ++st.sources[static_cast<std::size_t>(r.source[v])].vertices_out;
  }
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace itmnav::terrain
