#include "itmnav/terrain/decimation.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "itmnav/core/distance.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"

namespace itmnav::terrain {
namespace {

constexpr int kNone = -1;
int nextHalf(int h) { return h % 3 == 2 ? h - 2 : h + 1; }
int prevHalf(int h) { return h % 3 == 0 ? h + 2 : h - 1; }

/// A candidate collapse v -> w and its worst point error.
struct Candidate {
  int w = kNone;
  double error = std::numeric_limits<double>::infinity();
};

class Decimator {
 public:
  Decimator(const PolarMesh& m, const DecimationOptions& o) : m_(m), o_(o) {
    const std::size_t nv = m.vertexCount(), nt = m.triangleCount();
    v_.resize(3 * nt);
    opp_.assign(3 * nt, kNone);
    alive_.assign(nt, 1);
    head_.assign(nt, kNone);
    next_point_.assign(nv, kNone);
    vhe_.assign(nv, kNone);
    removed_.assign(nv, 0);
    locked_.assign(nv, 0);
    version_.assign(nv, 0);
    for (std::size_t t = 0; t < nt; ++t) {
      for (int k = 0; k < 3; ++k) v_[3 * t + k] = m.mesh.triangles[t][k];
    }
    linkOpposites();
    live_triangles_ = nt;
  }

  PolarMesh run(DecimationStats& st) {
    const std::size_t nt = m_.triangleCount();
    const auto target = static_cast<std::size_t>(std::ceil((1.0 - o_.target_ratio) * static_cast<double>(nt)));
    // Nearly coplanar first (paper §4): the key is v's distance to the plane of its ring. The
    // exact bound check runs when a vertex is popped; a vertex that fails waits until one of
    // its neighbours changes.
    using Entry = std::tuple<double, int, unsigned>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
    for (std::size_t v = 0; v < m_.vertexCount(); ++v) {
      if (vhe_[v] == kNone || locked_[v]) continue;
      queue.emplace(planarity(static_cast<int>(v)), static_cast<int>(v), version_[v]);
    }
    while (live_triangles_ > target && !queue.empty()) {
      const auto [key, v, version] = queue.top();
      queue.pop();
      if (removed_[v] || version != version_[v] || key > o_.max_error_m) continue;
      const Candidate c = evaluate(v);
      if (c.error > o_.max_error_m) continue;
      collapse(v, c.w);
      for (int x : touched_) {
        if (removed_[x] || locked_[x]) continue;
        ++version_[x];
        queue.emplace(planarity(x), x, version_[x]);
      }
    }
    st.reached_target = live_triangles_ <= target;
    return output(st);
  }

 private:
  void linkOpposites() {
    std::unordered_map<std::uint64_t, int> half;
    half.reserve(v_.size() * 2);
    auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
    std::vector<int> incident(m_.vertexCount(), 0);
    for (std::size_t h = 0; h < v_.size(); ++h) {
      const int a = v_[h], b = v_[nextHalf(static_cast<int>(h))];
      ++incident[a];
      if (!half.emplace(key(a, b), static_cast<int>(h)).second) {
        locked_[a] = locked_[b] = 1;  // the same directed edge twice: not a manifold, keep still
      }
      vhe_[a] = static_cast<int>(h);
    }
    for (std::size_t h = 0; h < v_.size(); ++h) {
      const int a = v_[h], b = v_[nextHalf(static_cast<int>(h))];
      const auto it = half.find(key(b, a));
      if (it != half.end() && v_[nextHalf(it->second)] == a) opp_[h] = it->second;
    }
    // A vertex whose triangles do not form one fan (a "bow tie") is locked.
    for (std::size_t v = 0; v < m_.vertexCount(); ++v) {
      if (vhe_[v] == kNone || locked_[v]) continue;
      if (static_cast<int>(star(static_cast<int>(v))) != incident[v]) locked_[v] = 1;
    }
  }

  /// Outgoing half-edges of v in fan order into star_; returns their count. boundary_ tells
  /// whether the fan is open (then star_.front() is v's first boundary edge).
  std::size_t star(int v) {
    star_.clear();
    int h = vhe_[v];
    // Rotate one way until the boundary or back to the start...
    int start = h;
    boundary_ = false;
    while (true) {
      const int o = opp_[h];
      if (o == kNone) {
        boundary_ = true;
        break;
      }
      h = nextHalf(o);
      if (h == start) break;
    }
    // ...then collect the other way.
    start = h;
    while (true) {
      star_.push_back(h);
      const int o = opp_[prevHalf(h)];
      if (o == kNone || o == start) break;
      h = o;
      if (star_.size() > 1000) break;  // cannot happen on a manifold fan
    }
    return star_.size();
  }

  /// Distance from v to the plane through its ring's centroid with the star's area-weighted
  /// normal: not an error bound, just the order in which vertices are tried.
  double planarity(int v) {
    star(v);
    Point centre = Point::Zero();
    Vector normal = Vector::Zero();
    const Point& pv = m_.mesh.vertices[v];
    for (int h : star_) {
      const Point& a = m_.mesh.vertices[v_[nextHalf(h)]];
      const Point& b = m_.mesh.vertices[v_[prevHalf(h)]];
      normal += (a - pv).cross(b - pv);
      centre += a + b;
    }
    centre /= 2.0 * static_cast<double>(star_.size());
    const double n = normal.norm();
    return n > 0 ? std::abs(normal.dot(pv - centre)) / n : 0.0;
  }

  Eigen::Vector2d param(int v, double az_ref) const { return {az_ref + wrapPi(m_.azimuth[v] - az_ref), m_.elevation[v]}; }

  static double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  }

  /// Sign of the mesh's triangles in the parameter plane (all share it).
  double meshSign(int t) const {
    const double az = m_.azimuth[v_[3 * t]];
    return orient(param(v_[3 * t], az), param(v_[3 * t + 1], az), param(v_[3 * t + 2], az)) > 0 ? 1.0 : -1.0;
  }

  /// Worst error of collapsing v into each admissible neighbour; the best of them.
  Candidate evaluate(int v) {
    const std::size_t k = star(v);
    if (k == 0) return {};
    const bool boundary = boundary_;
    std::vector<int> hs(star_.begin(), star_.end());
    ring_.clear();
    for (int h : hs) ring_.push_back(v_[nextHalf(h)]);
    if (boundary) ring_.push_back(v_[prevHalf(hs.back())]);
    gatherPoints(v, hs);
    const double sign = meshSign(hs[0] / 3);
    // Nearest neighbour first; the first collapse within the bound is taken.
    std::vector<std::pair<double, int>> order;
    auto offer = [&](int w) { order.emplace_back((m_.mesh.vertices[w] - m_.mesh.vertices[v]).squaredNorm(), w); };
    if (boundary) {
      offer(ring_.front());
      offer(ring_.back());
    } else {
      for (int w : ring_) offer(w);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [d2, w] : order) {
      const double e = collapseError(v, w, hs, boundary, sign, o_.max_error_m);
      if (e <= o_.max_error_m) return {w, e};
    }
    return {};
  }

  void gatherPoints(int v, const std::vector<int>& hs) {
    points_.clear();
    points_.push_back(v);
    for (int h : hs) {
      for (int p = head_[h / 3]; p != kNone; p = next_point_[p]) points_.push_back(p);
    }
  }

  /// New fan triangles of collapse v -> w (corner order kept), or false if invalid.
  bool fan(int v, int w, const std::vector<int>& hs, bool boundary, double sign, std::vector<std::array<int, 3>>& out) {
    out.clear();
    for (int h : hs) {
      const int t = h / 3;
      const int a = v_[nextHalf(h)], b = v_[prevHalf(h)];
      if (a == w || b == w) continue;
      std::array<int, 3> tri = {v_[3 * t], v_[3 * t + 1], v_[3 * t + 2]};
      for (int& x : tri) x = x == v ? w : x;
      const double az = m_.azimuth[w];
      const double o = orient(param(tri[0], az), param(tri[1], az), param(tri[2], az)) * sign;
      const Eigen::Vector2d e1 = param(tri[1], az) - param(tri[0], az), e2 = param(tri[2], az) - param(tri[0], az);
      if (o <= 1e-6 * std::max(e1.squaredNorm(), e2.squaredNorm())) return false;  // flipped or a sliver
      out.push_back(tri);
    }
    if (out.empty()) return false;
    if (boundary) {
      // The new boundary edge must not leave the old region: v's boundary corner is convex
      // or straight (the triangle (v, first, last) has the mesh's orientation or none).
      const double az = m_.azimuth[v];
      const double o = orient(param(v, az), param(ring_.front(), az), param(ring_.back(), az)) * sign;
      const double scale = (param(ring_.front(), az) - param(v, az)).squaredNorm() + (param(ring_.back(), az) - param(v, az)).squaredNorm();
      if (ring_.size() == 2 ? false : o < -1e-9 * scale) return false;
    }
    return true;
  }

  /// Link condition: v and w share exactly the vertices of the triangles on edge v-w.
  bool linkOk(int w, bool boundary) {
    const std::vector<int> ring_v = ring_;
    star(w);
    const bool w_boundary = boundary_;
    std::vector<int> ring_w;
    for (int h : star_) ring_w.push_back(v_[nextHalf(h)]);
    if (w_boundary && !star_.empty()) ring_w.push_back(v_[prevHalf(star_.back())]);
    int shared = 0;
    for (int a : ring_v) {
      if (a != w && std::find(ring_w.begin(), ring_w.end(), a) != ring_w.end()) ++shared;
    }
    return shared == (boundary ? 1 : 2);
  }

  double collapseError(int v, int w, const std::vector<int>& hs, bool boundary, double sign, double limit) {
    if (locked_[w]) return std::numeric_limits<double>::infinity();
    if (!fan(v, w, hs, boundary, sign, fan_)) return std::numeric_limits<double>::infinity();
    std::vector<std::array<int, 3>> fan_copy = fan_;
    const std::vector<int> ring_copy = ring_;
    const bool ok = linkOk(w, boundary);
    ring_ = ring_copy;
    if (!ok) return std::numeric_limits<double>::infinity();
    const double bound = std::min(limit, o_.max_error_m);
    double worst = 0;
    const double az = m_.azimuth[w];
    for (int p : points_) {
      const double e = pointError(p, fan_copy, az, nullptr);
      worst = std::max(worst, e);
      if (worst > bound) return worst;
    }
    return worst;
  }

  /// Distance from point p to the fan triangle covering it in the parameter plane (the
  /// nearest fan triangle when none covers it, as for points of a boundary sliver).
  double pointError(int p, const std::vector<std::array<int, 3>>& tris, double az, int* which) {
    const Eigen::Vector2d q = param(p, az);
    const Point& x = m_.mesh.vertices[p];
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const auto& t = tris[i];
      const Eigen::Vector2d a = param(t[0], az), b = param(t[1], az), c = param(t[2], az);
      const double area = orient(a, b, c);
      const double l0 = orient(b, c, q) / area, l1 = orient(c, a, q) / area, l2 = 1 - l0 - l1;
      if (l0 >= -1e-9 && l1 >= -1e-9 && l2 >= -1e-9) {
        if (which) *which = static_cast<int>(i);
        return pointTriangleDistance(x, m_.mesh.vertices[t[0]], m_.mesh.vertices[t[1]], m_.mesh.vertices[t[2]]);
      }
    }
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const auto& t = tris[i];
      const double d = pointTriangleDistance(x, m_.mesh.vertices[t[0]], m_.mesh.vertices[t[1]], m_.mesh.vertices[t[2]]);
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
    if (which) *which = best;
    return best_d;
  }

  void link(int a, int b) {
    if (a != kNone) opp_[a] = b;
    if (b != kNone) opp_[b] = a;
  }

  void collapse(int v, int w) {
    star(v);
    const bool boundary = boundary_;
    const std::vector<int> hs(star_.begin(), star_.end());
    ring_.clear();
    for (int h : hs) ring_.push_back(v_[nextHalf(h)]);
    if (boundary) ring_.push_back(v_[prevHalf(hs.back())]);
    gatherPoints(v, hs);
    const double sign = meshSign(hs[0] / 3);
    fan(v, w, hs, boundary, sign, fan_);
    // Triangles on edge v-w disappear; their two other edges are glued together.
    std::vector<int> live;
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
        --live_triangles_;
      } else {
        for (int k = 0; k < 3; ++k) {
          if (v_[3 * t + k] == v) v_[3 * t + k] = w;
        }
        live.push_back(t);
      }
    }
    removed_[v] = 1;
    vhe_[v] = kNone;
    touched_.clear();
    for (int t : live) {
      for (int k = 0; k < 3; ++k) {
        vhe_[v_[3 * t + k]] = 3 * t + k;
        touched_.push_back(v_[3 * t + k]);
      }
    }
    std::sort(touched_.begin(), touched_.end());
    touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
    // Reassign the points of the old star to the fan (same order as `live`).
    for (int t : live) head_[t] = kNone;
    const double az = m_.azimuth[w];
    for (int p : points_) {
      int which = -1;
      const double e = pointError(p, fan_, az, &which);
      max_assigned_ = std::max(max_assigned_, e);
      const int t = live[static_cast<std::size_t>(which)];
      next_point_[p] = head_[t];
      head_[t] = p;
    }
  }

  PolarMesh output(DecimationStats& st) {
    std::vector<int> keep;
    for (std::size_t t = 0; t < alive_.size(); ++t) {
      if (alive_[t]) keep.push_back(static_cast<int>(t));
    }
    PolarMesh current = m_;
    for (int t : keep) current.mesh.triangles[t] = Triangle(v_[3 * t], v_[3 * t + 1], v_[3 * t + 2]);
    PolarMesh out = subsetTriangles(current, keep);
    st.vertices_out = out.vertexCount();
    st.triangles_out = out.triangleCount();
    st.max_assigned_error_m = max_assigned_;
    return out;
  }

  const PolarMesh& m_;
  const DecimationOptions& o_;
  std::vector<int> v_, opp_, head_, next_point_, vhe_;
  std::vector<char> alive_, removed_, locked_;
  std::vector<unsigned> version_;
  std::size_t live_triangles_ = 0;
  double max_assigned_ = 0;
  // Scratch.
  std::vector<int> star_, ring_, points_, touched_;
  std::vector<std::array<int, 3>> fan_;
  bool boundary_ = false;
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
  Decimator d(in, o);
  return d.run(st);
}

}  // namespace itmnav::terrain
