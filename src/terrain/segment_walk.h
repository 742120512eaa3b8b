// Internal to decimation: the original mesh's edges that a segment between two of its vertices
// crosses, found by walking the original triangles along the segment in the (azimuth,
// elevation) plane. The work is the number of edges crossed; the binned edge index this
// replaced visited every edge of every bin the segment passed (~45 % of decimation time).
#pragma once

#include <Eigen/Core>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <vector>

#include "fresh_array.h"
#include "half_edge.h"
#include "vertex_corners.h"
#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain::detail {

class SegmentWalk {
 public:
  /// The original mesh, its corners and its half-edge twins (-1 on the boundary).
  SegmentWalk(const PolarMesh& m, const VertexCorners& corners, const FreshArray<int>& opposite)
      : m_(m), first_(corners.first), around_(corners.around), opp_(opposite), polar_(m.vertexCount()) {
    // (azimuth, elevation) side by side: every orientation test reads both (one cache line, not two).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, polar_.size(), 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t v = r.begin(); v != r.end(); ++v) polar_[v] = {m.azimuth[v], m.elevation[v]};
    });
    const std::size_t nt = m.triangleCount();
    if (nt > 0) {
      const double az = m.azimuth[m.mesh.triangles[0][0]];
      sign_ = orient(param(m.mesh.triangles[0][0], az), param(m.mesh.triangles[0][1], az), param(m.mesh.triangles[0][2], az)) > 0 ? 1 : -1;
    }
  }

  /// Calls f(p, q) for each original edge (p, q) crossing the open segment a -> b (azimuths
  /// unwrapped around `az`) until f returns false. Returns false when the walk cannot follow
  /// the segment inside the original mesh (it leaves the mesh, or round-off), which the caller
  /// treats as a refusal.
  template <class F>
  bool crossings(int a, int b, double az, F&& f) const {
    const Eigen::Vector2d A = param(a, az), B = param(b, az), d = B - A;
    auto side = [&](int v) { return sign_ * orient(A, B, param(v, az)); };
    int u = a;  // a vertex on the segment, when the walk stands on one
    int o = -1;  // else the half-edge it entered the current triangle through (left -> right)
    for (int guard = 0; guard < 100000; ++guard) {
      if (u >= 0) {
        if (u == b) return true;
        // Leave vertex u: the triangle whose corner at u contains the direction to b.
        const Eigen::Vector2d U = param(u, az);
        int next_u = -1, enter = -1;
        for (int c = first_[u]; c < first_[u + 1] && next_u < 0 && enter < 0; ++c) {
          const VertexCorners::Corner& corner = around_[static_cast<std::size_t>(c)];
          const int p = corner.next, q = corner.prev;
          const double sp = side(p), sq = side(q);
          auto forward = [&](int v) { return (param(v, az) - U).dot(d) > 0; };
          if (sp == 0 && forward(p)) next_u = p;
          else if (sq == 0 && forward(q)) next_u = q;
          else if (sp < 0 && sq > 0) enter = corner.opposite;  // the half-edge p -> q
        }
        if (next_u >= 0) {
          u = next_u;
          continue;
        }
        if (enter < 0) return false;
        const int p = m_.mesh.triangles[enter / 3][enter % 3], q = m_.mesh.triangles[enter / 3][(enter % 3 + 1) % 3];
        if (!f(p, q)) return true;
        o = opp_[enter];
        u = -1;
        if (o < 0) return false;
        continue;
      }
      const int t = o / 3, k = o % 3;
      const int left = m_.mesh.triangles[t][k], right = m_.mesh.triangles[t][(k + 1) % 3], r = m_.mesh.triangles[t][(k + 2) % 3];
      if (r == b) return true;
      const double sr = side(r);
      int leave;
      if (sr == 0) {
        u = r;
        continue;
      } else if (sr < 0) {
        if (!f(r, left)) return true;
        leave = 3 * t + (k + 2) % 3;  // r -> left
      } else {
        if (!f(right, r)) return true;
        leave = 3 * t + (k + 1) % 3;  // right -> r
      }
      o = opp_[leave];
      if (o < 0) return false;
    }
    return false;
  }

  /// Whether a-b is an edge of the original mesh: it crosses no original edge, so it needs no walk.
  bool originalEdge(int a, int b) const {
    for (int c = first_[a]; c < first_[a + 1]; ++c) {
      const VertexCorners::Corner& corner = around_[static_cast<std::size_t>(c)];
      if (corner.next == b || corner.prev == b) return true;
    }
    return false;
  }

  /// Calls f(next, prev) for each original triangle (v, next, prev) around vertex v.
  template <class F>
  void forEachTriangleAt(int v, F&& f) const {
    for (int c = first_[v]; c < first_[v + 1]; ++c) f(around_[static_cast<std::size_t>(c)].next, around_[static_cast<std::size_t>(c)].prev);
  }

  /// Calls f(r) for the third vertex r of each original triangle on the edge p-q (one or two).
  template <class F>
  void forEachTriangleOnEdge(int p, int q, F&& f) const {
    for (int c = first_[p]; c < first_[p + 1]; ++c) {
      const VertexCorners::Corner& corner = around_[static_cast<std::size_t>(c)];
      if (corner.next == q) f(corner.prev);
      else if (corner.prev == q) f(corner.next);
    }
  }

  /// Vertex v in the parameter plane, its azimuth unwrapped to within pi of az_ref (which lies
  /// in [0, 2 pi), as every azimuth does).
  Eigen::Vector2d param(int v, double az_ref) const {
    const Eigen::Vector2d& p = polar_[static_cast<std::size_t>(v)];
    double d = p.x() - az_ref;
    if (d > M_PI) d -= 2 * M_PI;
    else if (d <= -M_PI) d += 2 * M_PI;
    return {az_ref + d, p.y()};
  }

 private:
  static double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) { return orient2d(a, b, c); }
  const PolarMesh& m_;
  const std::vector<int>& first_;
  const std::vector<VertexCorners::Corner>& around_;
  const FreshArray<int>& opp_;
  std::vector<Eigen::Vector2d> polar_;  ///< per vertex, (azimuth, elevation)
  double sign_ = 1;
};

}  // namespace itmnav::terrain::detail
