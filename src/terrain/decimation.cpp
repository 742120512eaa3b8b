#include "itmnav/terrain/decimation.h"

#include <algorithm>
#include <memory>
#include <cmath>
#include <array>
#include <cstdint>
#include <limits>
#include <queue>

#include <tbb/parallel_for.h>

#include "itmnav/core/distance.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "azimuth_order.h"
#include "segment_walk.h"

namespace itmnav::terrain {
namespace {

constexpr int kNone = -1;

/// A vertex's place in the order vertices are tried: a fixed scramble of its index in the input
/// (Fibonacci hashing), so that any prefix of the order is spread evenly over the scan.
std::uint32_t tryOrder(int v) { return static_cast<std::uint32_t>(v) * 2654435761u; }

int nextHalf(int h) { return h % 3 == 2 ? h - 2 : h + 1; }
int prevHalf(int h) { return h % 3 == 0 ? h + 2 : h - 1; }

/// A candidate collapse v -> w and its worst point error (none: the least error a candidate
/// was refused by).
struct Candidate {
  int w = kNone;
  double error = std::numeric_limits<double>::infinity();
  bool skipped_unfree = false;  ///< a neighbour that is not free in the sector was not tried
};

/// A new edge and the fan triangles on either side (right: none on the star's rim, where the
/// other side is an outer triangle the collapse leaves alone).
struct CrossEdge {
  int a, b;
  int left, right;  ///< indices into the fan; right kNone on the rim
};

/// A triangle of a candidate's fan: its vertices, its corners in the parameter plane with its
/// signed doubled area there, and (once the fan is valid) its plane, which every error
/// against it reads.
struct FanTriangle {
  std::array<int, 3> corners;
  Eigen::Vector2d a, b, c;
  double area;
  Vector normal = Vector::Zero();  ///< (b - a) x (c - a) in 3D, not normalized
  double normal_norm = 0, normal_dot_a = 0;
  bool at_boundary = false;  ///< a corner lies on the mesh boundary
};

/// Per-thread working storage of the evaluation and the collapse.
struct Scratch {
  std::vector<int> star, star_back, ring, points, touched, star_v, ring_v, ring_w, live, retries;
  std::vector<std::pair<double, int>> order;
  std::vector<int> point_fan;        ///< per point, the fan triangle it lies in (negative: nearest, none covers it)
  std::vector<double> point_error;   ///< ... and its error
  std::vector<FanTriangle> fan;
  std::vector<CrossEdge> edges;
  std::vector<std::pair<int, int>> w_edges;  ///< per fan edge at w: its other end, its index in edges
  bool boundary = false;
};

/// What one greedy run achieved.
struct Progress {
  std::size_t removed = 0;  ///< triangles
  double max_assigned = 0;
};

class Decimator {
 public:
  /// Works on `input` in azimuth order (see azimuth_order.h); the result is in the input's numbering.
  Decimator(const detail::AzimuthOrder& ordered, const PolarMesh& input, const DecimationOptions& o)
      : m_(ordered.mesh), input_(input), ordered_(ordered), to_input_(ordered.to_input), o_(o), corners_(ordered.mesh) {
    const PolarMesh& m = m_;
    const std::size_t nv = m.vertexCount(), nt = m.triangleCount();
    v_.resize(3 * nt);
    opp_.assign(3 * nt, kNone);
    alive_.assign(nt, 1);
    head_.assign(nt, kNone);
    next_point_.assign(nv, kNone);
    vhe_.assign(nv, kNone);
    removed_.assign(nv, 0);
    locked_.assign(nv, 0);
    queued_.assign(nv, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nt), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t t = r.begin(); t < r.end(); ++t)
        for (int k = 0; k < 3; ++k) v_[3 * t + k] = m.mesh.triangles[t][k];
    });
    linkOpposites();
    on_boundary_.assign(nv, 0);
    outside_.assign(nv, 0);
    failures_.assign(nv, 0);
    refused_by_.assign(nv, 0);
    boundary_next_.assign(nv, kNone);
    // A vertex is on the boundary when a half-edge leaving or entering it has no twin; the
    // next boundary vertex is the far end of the one leaving it (two: a pinch, locked).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t a = r.begin(); a < r.end(); ++a)
        for (int c = corners_.first[a]; c < corners_.first[a + 1]; ++c) {
          const int h = corners_.corners[c];
          if (opp_[prevHalf(h)] == kNone) on_boundary_[a] = 1;
          if (opp_[h] != kNone) continue;
          on_boundary_[a] = 1;
          boundary_next_[a] = boundary_next_[a] == kNone ? v_[nextHalf(h)] : kAmbiguous;
        }
    });
    original_opp_ = opp_;
    walk_ = std::make_unique<detail::SegmentWalk>(m_, corners_, original_opp_);
  }

  PolarMesh run(DecimationStats& st) {
    const std::size_t nt = m_.triangleCount(), nv = m_.vertexCount();
    const auto target = static_cast<std::size_t>(std::ceil((1.0 - o_.target_ratio) * static_cast<double>(nt)));
    const std::size_t to_remove = nt - std::min(nt, target);
    // Two rounds of azimuth sectors in parallel. A vertex is free in a round when it and all its
    // neighbours lie in its sector; only free vertices are removed, and only into free
    // neighbours. No edge ever joins two sectors' free vertices: a collapse v -> w only adds
    // edges from w to v's neighbours, which are free in the sector or not free at all. So every
    // triangle a sector's collapse reads or writes (the stars of v and w, and the triangles
    // across their edges) has a free corner of that sector, no two sectors share one, and the
    // sectors share the mesh without locks; the result does not depend on the threads (the
    // sectors are fixed). The second round's sectors are shifted by half a sector, so that the
    // vertices the first left along its sector edges are free; what is left then goes in one
    // greedy run.
    const int sectors = static_cast<int>(std::clamp<std::size_t>(nt / kMinTrianglesPerSector, 1, kSectors));
    std::vector<int> rest;
    for (std::size_t v = 0; v < nv; ++v) rest.push_back(static_cast<int>(v));
    Progress total;
    for (int round = 0; round < 2 && sectors > 1 && total.removed < to_remove && !rest.empty(); ++round) {
      assignSectors(sectors, 0.5 * round, round == 0);
      deferred_.assign(nv, 0);
      std::vector<std::vector<int>> seeds(sectors);
      for (int v : rest) {
        if (free_[v]) seeds[sector_of_[v]].push_back(v);
        else if (vhe_[v] != kNone) deferred_[v] = 1;
      }
      std::vector<Progress> done(sectors);
      const std::size_t quota = to_remove - total.removed;
      tbb::parallel_for(0, sectors, [&](int k) {
        Scratch s;
        greedy(seeds[k], k, quota * seeds[k].size() / std::max<std::size_t>(1, rest.size()), s, done[k]);
      });
      for (const Progress& p : done) total.removed += p.removed, total.max_assigned = std::max(total.max_assigned, p.max_assigned);
      rest.clear();
      for (std::size_t v = 0; v < nv; ++v)
        if (deferred_[v] && !removed_[v]) rest.push_back(static_cast<int>(v));
      if (!rest.empty()) restoreVertexHalfEdges(round == 0);  // else nothing reads them again
    }
    Progress last;
    assignSectors(1, 0);
    if (total.removed < to_remove) greedy(rest, -1, to_remove - total.removed, scratch_, last);
    max_assigned_ = std::max(total.max_assigned, last.max_assigned);
    st.reached_target = total.removed + last.removed >= to_remove;
    return output(st);
  }

 private:
  /// Sectors of a large scan: more of them share the work between the threads more evenly,
  /// fewer leave fewer vertices on their edges for the second round. Measured on sick360 scans
  /// of MET on two threads, against 16: 12 took 10 % more time, 24 and 32 about 3 % less, 48
  /// 3-5 % more, 64 15 % more. A smaller scan gets one sector per kMinTrianglesPerSector
  /// triangles (one: the greedy runs alone).
  static constexpr std::size_t kSectors = 32;
  static constexpr std::size_t kMinTrianglesPerSector = 2500;

  /// Sectors of equal azimuth span over the scan's azimuths, starting `shift` sectors in (the
  /// sector straddling the start and end is one), and which vertices are free in them. One
  /// sector: none, every vertex is free. `from_original`: no collapse has run yet.
  void assignSectors(int sectors, double shift, bool from_original = false) {
    const std::size_t nv = m_.vertexCount();
    sector_of_.assign(nv, -1);
    free_.assign(nv, 1);
    if (sectors <= 1) return;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v < r.end(); ++v)
        if (vhe_[v] != kNone)
          sector_of_[v] = static_cast<int>(std::floor(ordered_.position(static_cast<int>(v)) * sectors + shift)) % sectors;
    });
    // Before any collapse a vertex's neighbours are its corners' (contiguous), after, its star's.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
      Scratch s;
      for (std::size_t v = r.begin(); v < r.end(); ++v) {
        if (vhe_[v] == kNone) {
          free_[v] = 0;
          continue;
        }
        auto other = [&](int x) { return sector_of_[x] != sector_of_[v]; };
        if (from_original) {
          for (int c = corners_.first[v]; c < corners_.first[v + 1]; ++c)
            if (other(corners_.around[c].next) || other(corners_.around[c].prev)) free_[v] = 0;
          continue;
        }
        star(static_cast<int>(v), s);
        for (int h : s.star)
          if (other(v_[nextHalf(h)]) || other(v_[prevHalf(h)])) free_[v] = 0;
      }
    });
  }

  /// A sector's collapse leaves the half-edge of a vertex that is not free alone (another
  /// sector may be writing it), so it may point into a removed triangle: each such vertex gets
  /// one of its live triangles' corners back. After a round that started from the original
  /// mesh, such a vertex's live triangles are some of its original ones (a collapse only
  /// renames free vertices), its corners' half-edges.
  void restoreVertexHalfEdges(bool from_original) {
    if (from_original) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vhe_.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t x = r.begin(); x < r.end(); ++x) {
          if (free_[x] || vhe_[x] == kNone) continue;
          for (int c = corners_.first[x]; c < corners_.first[x + 1]; ++c)
            if (alive_[corners_.corners[c] / 3]) {
              vhe_[x] = corners_.corners[c];
              break;
            }
        }
      });
      return;
    }
    for (std::size_t t = 0; t < alive_.size(); ++t) {
      if (!alive_[t]) continue;
      for (int k = 0; k < 3; ++k)
        if (!free_[v_[3 * t + k]]) vhe_[v_[3 * t + k]] = static_cast<int>(3 * t + k);
    }
  }

  /// Vertices are tried in a fixed scrambled order (tryOrder), each by the exact bound check.
  /// Nearly coplanar first (the distance of a vertex to the plane of its ring, the order this
  /// replaced) left 5-7 % more triangles and took more time: see DESIGN.md. A vertex refused
  /// once is tried once more, after the queue has run dry, if one of its neighbours changed
  /// since and its refusal was near the bound (see kRetryWithin). Stops once `quota`
  /// triangles are removed; as the order is spread evenly, a target reached early still thins
  /// the whole sector evenly. In a sector, a vertex it may not change (or left in the queue at
  /// the end) is deferred to phase 2.
  void greedy(const std::vector<int>& seeds, int sector, std::size_t quota, Scratch& s, Progress& progress) {
    // A vertex has at most one entry in the queue: one integer, its place in the order above
    // the vertex. A queued vertex whose star changes keeps its entry.
    std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> queue;
    auto push = [&](int x) {
      if (queued_[x]) return;
      queued_[x] = 1;
      queue.push(std::uint64_t(tryOrder(to_input_[x])) << 32 | std::uint32_t(x));
    };
    for (int v : seeds) {
      if (vhe_[v] == kNone || !tried(v) || removed_[v] || !free_[v]) continue;
      push(v);
    }
    // Refused vertices whose stars changed, for their second try. Tried at the first change,
    // few succeed; tried once the queue is dry, after all the changes around them, more do.
    std::vector<int>& retries = s.retries;
    retries.clear();
    bool retrying = false;
    for (;;) {
      if (queue.empty() && !retrying) {
        retrying = true;
        std::sort(retries.begin(), retries.end());
        retries.erase(std::unique(retries.begin(), retries.end()), retries.end());
        for (int x : retries)
          if (!removed_[x] && tried(x) && refused_by_[x] <= kRetryWithin * o_.max_error_m) push(x);
      }
      if (progress.removed >= quota || queue.empty()) break;
      const int v = static_cast<int>(queue.top() & 0xffffffffu);
      queue.pop();
      if (removed_[v]) continue;
      queued_[v] = 0;
      const Candidate c = evaluate(v, s);
      if (c.error > o_.max_error_m) {
        if (c.skipped_unfree) {  // it may still go into a neighbour outside the sector, later
          deferred_[v] = 1;
          continue;
        }
        // A vertex refused this often rarely succeeds later: stop trying (bounds the work).
        ++failures_[v];
        refused_by_[v] = static_cast<float>(c.error);
        continue;
      }
      collapse(v, c, s, progress);
      for (int x : s.touched) {
        if (!free_[x] || removed_[x] || !tried(x)) continue;
        if (failures_[x] > 0 && !retrying) retries.push_back(x);
        else push(x);
      }
    }
    for (; !queue.empty(); queue.pop()) {
      const int v = static_cast<int>(queue.top() & 0xffffffffu);
      if (sector >= 0 && !removed_[v]) deferred_[v] = 1;
      queued_[v] = 0;
    }
  }

  /// Whether v is still worth trying to remove. A vertex given up stays a target for its
  /// neighbours' collapses; a locked one does not.
  bool tried(int v) const { return !locked_[v] && failures_[v] < kMaxFailures; }

  void linkOpposites() {
    // Each vertex sets the twins of the half-edges leaving it (in parallel: nothing shared is
    // written). The twin of v -> b is the half-edge b -> v, which comes into v: the one before
    // a corner of v whose previous corner is b, so v's own corners hold both. The same
    // directed edge twice (either way) marks a non-manifold vertex, locked afterwards.
    std::vector<char> repeated(m_.vertexCount(), 0);
    tbb::parallel_for(std::size_t(0), m_.vertexCount(), [&](std::size_t v) {
      const int* c = corners_.corners.data();
      const auto* around = corners_.around.data();  // each corner's next and previous vertices
      const int begin = corners_.first[v], end = corners_.first[v + 1];
      if (begin == end) return;
      vhe_[v] = c[begin];
      for (int i = begin; i < end; ++i) {
        const int b = around[i].next;
        int twins = 0;
        for (int j = begin; j < end; ++j) {
          if (j > i && around[j].next == b) repeated[v] = 1;
          if (around[j].prev == b) opp_[c[i]] = prevHalf(c[j]), ++twins;
        }
        if (twins > 1) repeated[v] = 1;
      }
    });
    for (std::size_t v = 0; v < m_.vertexCount(); ++v) {
      if (!repeated[v]) continue;
      const auto* around = corners_.around.data();
      for (int i = corners_.first[v]; i < corners_.first[v + 1]; ++i)
        for (int j = i + 1; j < corners_.first[v + 1]; ++j)
          if (around[i].next == around[j].next) locked_[v] = locked_[around[i].next] = 1;  // both ends
    }
    // A vertex whose triangles do not form one fan (a "bow tie") is locked: rotating from one
    // corner meets fewer corners than the vertex has.
    tbb::parallel_for(std::size_t(0), m_.vertexCount(), [&](std::size_t v) {
      if (vhe_[v] == kNone || locked_[v]) return;
      const int corners = corners_.first[v + 1] - corners_.first[v];
      int seen = 1;
      for (int h = opp_[prevHalf(vhe_[v])]; h != kNone && h != vhe_[v] && seen <= corners; h = opp_[prevHalf(h)]) ++seen;
      if (seen < corners) {
        for (int h = opp_[vhe_[v]]; h != kNone && seen <= corners; h = opp_[nextHalf(h)]) ++seen;  // the other way, on a boundary
      }
      if (seen != corners) locked_[v] = 1;
    });
  }

  /// Outgoing half-edges of v in fan order into s.star; returns their count. s.boundary tells
  /// whether the fan is open (then s.star.front() is v's first boundary edge).
  std::size_t star(int v, Scratch& s) {
    s.star.clear();
    s.boundary = false;
    // Collect one way round; an interior vertex is done when the walk is back at the start.
    const int start = vhe_[v];
    for (int h = start;;) {
      s.star.push_back(h);
      const int o = opp_[prevHalf(h)];
      if (o == start) return s.star.size();
      if (o == kNone) break;
      h = o;
      if (s.star.size() > 1000) return s.star.size();  // cannot happen on a manifold fan
    }
    // On the boundary: the part the other way round from the start goes first, so that
    // s.star.front() is v's first boundary edge.
    s.boundary = true;
    s.star_back.clear();
    for (int h = start;;) {
      const int o = opp_[h];
      if (o == kNone) break;
      h = nextHalf(o);
      s.star_back.push_back(h);
      if (s.star_back.size() > 1000) break;
    }
    s.star.insert(s.star.begin(), s.star_back.rbegin(), s.star_back.rend());
    return s.star.size();
  }

  Eigen::Vector2d param(int v, double az_ref) const { return walk_->param(v, az_ref); }

  static double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  }

  /// Sign of the mesh's triangles in the parameter plane (all share it).
  double meshSign(int t) const {
    const double az = m_.azimuth[v_[3 * t]];
    return orient(param(v_[3 * t], az), param(v_[3 * t + 1], az), param(v_[3 * t + 2], az)) > 0 ? 1.0 : -1.0;
  }

  /// Worst error of collapsing v into each admissible neighbour; the best of them.
  Candidate evaluate(int v, Scratch& s) {
    const std::size_t k = star(v, s);
    if (k == 0) return {};
    const bool boundary = s.boundary;
    std::vector<int>& hs = s.star_v;
    hs.assign(s.star.begin(), s.star.end());
    s.ring.clear();
    for (int h : hs) s.ring.push_back(v_[nextHalf(h)]);
    if (boundary) s.ring.push_back(v_[prevHalf(hs.back())]);
    gatherPoints(v, hs, s);
    const double sign = meshSign(hs[0] / 3);
    // Nearest neighbour first; the first collapse within the bound is taken.
    std::vector<std::pair<double, int>>& order = s.order;
    order.clear();
    auto offer = [&](int w) { order.emplace_back((m_.mesh.vertices[w] - m_.mesh.vertices[v]).squaredNorm(), w); };
    if (boundary) {
      offer(s.ring.front());
      offer(s.ring.back());
    } else {
      for (int w : s.ring) offer(w);
    }
    std::sort(order.begin(), order.end());
    if (order.size() > kCandidates) order.resize(kCandidates);
    Candidate none;
    for (const auto& [d2, w] : order) {
      if (!free_[w]) {
        none.skipped_unfree = true;
        continue;
      }
      const double e = collapseError(v, w, hs, boundary, sign, o_.max_error_m, s);
      if (e <= o_.max_error_m) return {w, e};
      none.error = std::min(none.error, e);
    }
    return none;
  }

  void gatherPoints(int v, const std::vector<int>& hs, Scratch& s) {
    s.points.clear();
    s.points.push_back(v);
    for (int h : hs) {
      for (int p = head_[h / 3]; p != kNone; p = next_point_[p]) s.points.push_back(p);
    }
  }

  /// New fan triangles of collapse v -> w (corner order kept), or false if invalid.
  bool fan(int v, int w, const std::vector<int>& hs, bool boundary, double sign, std::vector<FanTriangle>& out, Scratch& s) {
    out.clear();
    for (int h : hs) {
      const int t = h / 3;
      const int a = v_[nextHalf(h)], b = v_[prevHalf(h)];
      if (a == w || b == w) continue;
      std::array<int, 3> tri = {v_[3 * t], v_[3 * t + 1], v_[3 * t + 2]};
      for (int& x : tri) x = x == v ? w : x;
      const double az = m_.azimuth[w];
      const Eigen::Vector2d p0 = param(tri[0], az), p1 = param(tri[1], az), p2 = param(tri[2], az);
      const double area = orient(p0, p1, p2);
      if (area * sign <= 1e-6 * std::max((p1 - p0).squaredNorm(), (p2 - p0).squaredNorm())) return false;  // flipped or a sliver
      out.push_back({tri, p0, p1, p2, area});
    }
    if (out.empty()) return false;
    if (boundary) {
      // The new boundary edge must not leave the old region: v's boundary corner is convex
      // or straight (the triangle (v, first, last) has the mesh's orientation or none).
      const double az = m_.azimuth[v];
      const double o = orient(param(v, az), param(s.ring.front(), az), param(s.ring.back(), az)) * sign;
      const double scale = (param(s.ring.front(), az) - param(v, az)).squaredNorm() + (param(s.ring.back(), az) - param(v, az)).squaredNorm();
      if (s.ring.size() == 2 ? false : o < -1e-9 * scale) return false;
    }
    return true;
  }

  /// Link condition: v and w share exactly the vertices of the triangles on edge v-w.
  bool linkOk(int w, bool boundary, Scratch& s) {
    s.ring_v.assign(s.ring.begin(), s.ring.end());
    star(w, s);
    const bool w_boundary = s.boundary;
    s.ring_w.clear();
    for (int h : s.star) s.ring_w.push_back(v_[nextHalf(h)]);
    if (w_boundary && !s.star.empty()) s.ring_w.push_back(v_[prevHalf(s.star.back())]);
    int shared = 0;
    for (int a : s.ring_v) {
      if (a != w && std::find(s.ring_w.begin(), s.ring_w.end(), a) != s.ring_w.end()) ++shared;
    }
    return shared == (boundary ? 1 : 2);
  }

  double collapseError(int v, int w, const std::vector<int>& hs, bool boundary, double sign, double limit, Scratch& s) {
    if (locked_[w]) return std::numeric_limits<double>::infinity();
    if (!fan(v, w, hs, boundary, sign, s.fan, s)) return std::numeric_limits<double>::infinity();
    const double bound = std::min(limit, o_.max_error_m);
    if (boundary && boundaryChainError(s.ring.back(), s.ring.front(), bound) > bound) return std::numeric_limits<double>::infinity();
    for (FanTriangle& t : s.fan) {
      const Point &a = m_.mesh.vertices[t.corners[0]], &b = m_.mesh.vertices[t.corners[1]], &c = m_.mesh.vertices[t.corners[2]];
      t.normal = (b - a).cross(c - a);
      t.normal_norm = t.normal.norm();
      t.normal_dot_a = t.normal.dot(a);
      t.at_boundary = on_boundary_[t.corners[0]] || on_boundary_[t.corners[1]] || on_boundary_[t.corners[2]];
    }
    const std::vector<FanTriangle>& fan_copy = s.fan;
    double worst = 0;
    const double az = m_.azimuth[w];
    s.point_fan.clear();
    s.point_error.clear();
    for (int p : s.points) {
      int which = -1;
      const double e = pointError(p, fan_copy, az, &which, bound);
      // Only points cut off by a boundary collapse may lie outside every new triangle.
      if (which < 0 && !boundary && !outside_[p]) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, e);
      if (worst > bound) return worst;
      s.point_fan.push_back(which);  // within the bound, e is exact
      s.point_error.push_back(e);
    }
    worst = std::max(worst, crossingError(fan_copy, w, az, bound, s));
    if (worst > bound) return worst;
    // The link condition (topology) last: with the fan valid in the parameter plane it holds
    // (an edge from w to a ring vertex outside v's star would be the new edge's own segment),
    // so it is a safety net, and the candidates refused above need not walk w's star. It
    // leaves s.fan and s.ring alone.
    return linkOk(w, boundary, s) ? worst : std::numeric_limits<double>::infinity();
  }

  /// The new boundary edge (from, to) of a boundary collapse, against the stretch of the
  /// original boundary it replaces (the boundary only ever loses vertices, in its own order).
  /// The parameter plane does not see this error: a boundary edge at constant elevation is
  /// straight there, but in 3D it is a chord of the measured arc, cutting into the hole or
  /// shadow beside it by the sagitta. The chord stays within e of the original boundary if
  /// every original boundary vertex on the way is within e of it (each piece of the chord is
  /// then within e of the original edge between the two vertices nearest it).
  double boundaryChainError(int from, int to, double bound) const {
    const Point& a = m_.mesh.vertices[from];
    const Point& b = m_.mesh.vertices[to];
    double worst = 0;
    int p = boundary_next_[from];
    for (std::size_t steps = 0; p != to; ++steps, p = boundary_next_[p]) {
      if (p < 0 || p == from || steps > m_.vertexCount()) return std::numeric_limits<double>::infinity();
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
  double crossingError(const std::vector<FanTriangle>& tris, int w, double az, double bound, Scratch& s) {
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
    for (const auto& e : s.edges) {
      if (e.right == kNone && walk_->originalEdge(e.a, e.b)) continue;
      const Eigen::Vector2d A = param(e.a, az), B = param(e.b, az), ab = B - A;
      const bool inside = walk_->crossings(e.a, e.b, az, [&](int p, int q) {
        const Eigen::Vector2d P = param(p, az), d = param(q, az) - P;
        const double denom = cross2(d, ab);
        if (std::abs(denom) < 1e-18) return true;
        const double t = std::clamp(cross2(A - P, ab) / denom, 0.0, 1.0);
        const double u = std::clamp(cross2(A - P, d) / denom, 0.0, 1.0);
        const Point x = m_.mesh.vertices[p] + t * (m_.mesh.vertices[q] - m_.mesh.vertices[p]);
        // The new edge's point at the crossing lies on both triangles: its distance to x bounds
        // theirs from above (and is all the check needs, most of the time).
        const double to_edge = (m_.mesh.vertices[e.a] + u * (m_.mesh.vertices[e.b] - m_.mesh.vertices[e.a]) - x).norm();
        // The original surface at x bounds both triangles on the new edge: each one's region
        // ends there, and linearity only holds with every corner of the overlay checked.
        const double range = x.norm();
        double dist = errorAgainst(x, range, tris[static_cast<std::size_t>(e.left)], bound, to_edge);
        if (e.right != kNone && dist <= bound)
          dist = std::max(dist, errorAgainst(x, range, tris[static_cast<std::size_t>(e.right)], bound, to_edge));
        worst = std::max(worst, dist);
        return worst <= bound;
      });
      if (!inside) return std::numeric_limits<double>::infinity();  // off the original mesh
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
  /// parameter plane (same barycentric coordinates there). With the bound both ways it is the
  /// error, never the smaller distance to t: the reverse bound rests on it, as the distance
  /// between the two surfaces at one place is linear within each cell of their overlay, so it
  /// peaks at a cell corner (an original point, a crossing or a new vertex). The distance to t
  /// alone let a decimated surface 1.52 cm from the OS0-128 capture through. With the
  /// points-to-mesh bound only, `upper` within the bound stands in for the point-to-triangle
  /// distance (an upper bound of it, so no collapse the exact check refuses is accepted).
  double errorAgainst(const Point& x, double range, const FanTriangle& t, double bound = std::numeric_limits<double>::infinity(),
                      double upper = -1) const {
    auto distance = [&] {
      if (upper >= 0 && upper <= bound) return upper;
      return pointTriangleDistance(x, m_.mesh.vertices[t.corners[0]], m_.mesh.vertices[t.corners[1]], m_.mesh.vertices[t.corners[2]]);
    };
    if (!o_.along_line_of_sight && !t.at_boundary) return distance();
    // The ray through x meets the triangle's plane at range * (n . a) / (n . x) from the sensor.
    const double n_dot_x = t.normal.dot(x);
    if (std::abs(n_dot_x) < 1e-12 * t.normal_norm * range) return std::numeric_limits<double>::infinity();  // grazing
    const double on_ray = range * std::abs(t.normal_dot_a - n_dot_x) / std::abs(n_dot_x);
    if (on_ray > bound) return on_ray;
    if (o_.along_line_of_sight && upper >= 0) return std::max(upper, on_ray);
    return std::max(distance(), on_ray);
  }

  /// Error of point p against the fan triangle covering it in the parameter plane, given its
  /// point at p's place there (see errorAgainst); against the nearest fan triangle when none
  /// covers it, as for points of a boundary sliver.
  double pointError(int p, const std::vector<FanTriangle>& tris, double az, int* which,
                    double bound = std::numeric_limits<double>::infinity()) {
    const Eigen::Vector2d q = param(p, az);
    const Point& x = m_.mesh.vertices[p];
    const double range = x.norm();
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const FanTriangle& t = tris[i];
      const double l0 = orient(t.b, t.c, q) / t.area, l1 = orient(t.c, t.a, q) / t.area, l2 = 1 - l0 - l1;
      if (l0 >= -1e-9 && l1 >= -1e-9 && l2 >= -1e-9) {
        if (which) *which = static_cast<int>(i);
        const Point here = l0 * m_.mesh.vertices[t.corners[0]] + l1 * m_.mesh.vertices[t.corners[1]] + l2 * m_.mesh.vertices[t.corners[2]];
        return errorAgainst(x, range, tris[i], bound, (here - x).norm());
      }
    }
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const double d = errorAgainst(x, range, tris[i]);
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    if (which) *which = -1 - best;  // covered by none: the nearest, encoded negative
    return best_d;
  }

  void link(int a, int b) {
    if (a != kNone) opp_[a] = b;
    if (b != kNone) opp_[b] = a;
  }

  /// Collapses v into c.w, as evaluate(v) left it: v's star in s.star_v, its ring in s.ring,
  /// its points in s.points with their fan triangles and errors, and the fan of c.w in s.fan
  /// (the accepted candidate was the last).
  void collapse(int v, const Candidate& c, Scratch& s, Progress& progress) {
    const int w = c.w;
    const std::vector<int>& hs = s.star_v;
    // Triangles on edge v-w disappear; their two other edges are glued together.
    std::vector<int>& live = s.live;
    live.clear();
    for (int h : hs) {
      const int t = h / 3;
      const int a = v_[nextHalf(h)], b = v_[prevHalf(h)];
      if (a == w || b == w) {
        int e_vx = kNone, e_wx = kNone;  // the edges (v, x) and (w, x), x the third vertex
        for (int k = 0; k < 3; ++k) {
          const int hk = 3 * t + k, from = v_[hk], to = v_[nextHalf(hk)];
          if ((from == v && to != w) || (to == v && from != w)) e_vx = hk;
          if ((from == w && to != v) || (to == w && from != v)) e_wx = hk;
        }
        link(opp_[e_vx], opp_[e_wx]);
        for (int k = 0; k < 3; ++k) opp_[3 * t + k] = kNone;
        alive_[t] = 0;
        head_[t] = kNone;
        ++progress.removed;
      } else {
        for (int k = 0; k < 3; ++k) {
          if (v_[3 * t + k] == v) v_[3 * t + k] = w;
        }
        live.push_back(t);
      }
    }
    removed_[v] = 1;
    vhe_[v] = kNone;
    s.touched.clear();
    for (int t : live) {
      for (int k = 0; k < 3; ++k) {
        const int x = v_[3 * t + k];
        if (free_[x]) vhe_[x] = 3 * t + k;  // else restoreVertexHalfEdges, after the round
        s.touched.push_back(x);
      }
    }
    std::sort(s.touched.begin(), s.touched.end());
    s.touched.erase(std::unique(s.touched.begin(), s.touched.end()), s.touched.end());
    // Reassign the points of the old star to the fan (same order as `live`).
    for (int t : live) head_[t] = kNone;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const int p = s.points[i];
      int which = s.point_fan[i];
      progress.max_assigned = std::max(progress.max_assigned, s.point_error[i]);
      if (which < 0) {
        which = -1 - which;
        outside_[p] = 1;  // in the sliver a boundary collapse gave up
      }
      const int t = live[static_cast<std::size_t>(which)];
      next_point_[p] = head_[t];
      head_[t] = p;
    }
  }

  PolarMesh output(DecimationStats& st) {
    std::vector<Triangle> triangles;
    for (std::size_t t = 0; t < alive_.size(); ++t)
      if (alive_[t]) triangles.emplace_back(to_input_[v_[3 * t]], to_input_[v_[3 * t + 1]], to_input_[v_[3 * t + 2]]);
    PolarMesh out = withTriangles(input_, std::move(triangles));
    st.vertices_out = out.vertexCount();
    st.triangles_out = out.triangleCount();
    st.max_assigned_error_m = max_assigned_;
    return out;
  }

  const PolarMesh& m_;
  const PolarMesh& input_;
  const detail::AzimuthOrder& ordered_;
  const std::vector<int>& to_input_;  ///< ordered_.to_input
  const DecimationOptions& o_;
  std::vector<int> v_, opp_, head_, next_point_, vhe_;
  std::vector<char> alive_, removed_, locked_, on_boundary_, outside_;
  detail::VertexCorners corners_;  ///< of the original mesh
  std::vector<int> original_opp_;
  std::vector<int> boundary_next_;  ///< the next vertex along the original boundary (kNone inside)
  static constexpr int kAmbiguous = -2;
  std::unique_ptr<detail::SegmentWalk> walk_;
  static constexpr unsigned char kMaxFailures = 2;
  std::vector<unsigned char> failures_;
  std::vector<float> refused_by_;  ///< after a refusal: the least error a candidate was refused by (a lower bound of the best one's)
  /// A refused vertex is tried again only if its refusal was within this many bounds. Measured
  /// on sick360 scans of MET: second tries succeeded for 9 % of the vertices refused within 1.1
  /// bounds, for 1.3 % of those refused by 1.5 to 2, and for none refused by more.
  static constexpr double kRetryWithin = 1.6;
  /// Only the nearest neighbours are candidates: with the farther ones dropped a decimation
  /// took about 9 % less time and, given the late retries, removed as much.
  static constexpr std::size_t kCandidates = 4;
  std::vector<char> queued_;        ///< the vertex has an entry in its greedy run's queue
  std::vector<int> sector_of_;  ///< the azimuth sector of each vertex (phase 1)
  std::vector<char> free_;      ///< the vertex and all its neighbours lie in its sector
  std::vector<char> deferred_;  ///< left for phase 2
  double max_assigned_ = 0;
  Scratch scratch_;  ///< the sequential parts'
};

}  // namespace

PolarMesh decimate(const PolarMesh& in, const DecimationOptions& o, DecimationStats* stats) {
  if (!(o.max_error_m > 0)) throw InvalidArgument("decimation.max_error_m must be > 0");
  if (!(o.target_ratio >= 0 && o.target_ratio < 1)) throw InvalidArgument("decimation.target_ratio must be in [0, 1)");
  DecimationStats local;
  DecimationStats& st = stats ? *stats : local;
  st = {};
  st.vertices_in = in.vertexCount();
  st.triangles_in = in.triangleCount();
  if (in.triangleCount() == 0) {
    st.reached_target = true;
    return in;
  }
  const detail::AzimuthOrder ordered = detail::azimuthOrder(in);
  Decimator d(ordered, in, o);
  return d.run(st);
}

}  // namespace itmnav::terrain
