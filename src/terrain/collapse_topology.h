// Internal to decimation: the mesh being decimated as half-edges, and what a half-edge
// collapse v -> w does to them (Hoppe, "Progressive meshes", SIGGRAPH 1996: the edge collapse;
// Dey et al., "Topology preserving edge contraction", 1999: the link condition).
//
// Half-edge 3t + k runs from corner k to corner k + 1 of triangle t (half_edge.h); `twin`
// pairs a half-edge with its opposite (kNone on the boundary). A vertex keeps one outgoing
// half-edge; its star is the fan of half-edges reached by rotating around it. Non-manifold
// vertices (an edge used twice the same way, a "bow tie") are locked: never collapsed, nor
// collapsed into.
#pragma once

#include <vector>

#include "azimuth_order.h"
#include "fresh_array.h"
#include "half_edge.h"
#include "itmnav/terrain/polar_mesh.h"
#include "segment_walk.h"

namespace itmnav::terrain::detail {

/// A vertex's outgoing half-edges in fan order, and its ring (their far ends; on the
/// boundary one more, the last triangle's other vertex).
struct Star {
  std::vector<int> half_edges, back, ring;
  bool boundary = false;  ///< the fan is open (then half_edges.front() leaves along the boundary)
};

class CollapseTopology {
 public:
  /// The azimuth-ordered mesh; `corners` are its vertices' corners (built once, shared with
  /// the segment walk).
  CollapseTopology(const PolarMesh& mesh, const VertexCorners& corners);

  /// v's star into `s` (half-edges and ring); false when v has no triangle left.
  bool star(int v, Star& s) const;
  /// The link condition for collapsing v (ring `v_ring`, open fan when `boundary`) into w: v
  /// and w share exactly the vertices of the triangles on edge v-w. Uses `scratch` for w's star.
  bool linkOk(const std::vector<int>& v_ring, int w, bool boundary, Star& scratch) const;

  /// Collapses v into w over v's star `v_star`: the triangles on edge v-w go (their other two
  /// edges glued together), the rest get w for v. `live` receives the surviving triangles of
  /// the star in star order; returns the number of triangles removed. Vertices for which
  /// `may_write(x)` is false keep their half-edge (another sector may be writing it; see
  /// restoreVertexHalfEdges).
  template <class MayWrite>
  int collapse(int v, int w, const std::vector<int>& v_star, std::vector<int>& live, MayWrite&& may_write);

  /// Gives every vertex for which `keep(x)` is true (not written in a round) one of its live
  /// triangles' corners back. `from_original`: no collapse has touched such vertices' original
  /// triangles except to remove them, so their corners in the original mesh are searched.
  template <class Keep>
  void restoreVertexHalfEdges(bool from_original, Keep&& keep);

  /// The triangles left, in the ordered mesh's numbering.
  std::vector<Triangle> liveTriangles() const;

  int vertex(int half_edge) const { return v_[static_cast<std::size_t>(half_edge)]; }
  int twin(int half_edge) const { return opp_[static_cast<std::size_t>(half_edge)]; }
  bool hasTriangles(int v) const { return vhe_[static_cast<std::size_t>(v)] != kNone; }
  bool alive(int t) const { return alive_[static_cast<std::size_t>(t)] != 0; }
  bool locked(int v) const { return locked_[static_cast<std::size_t>(v)] != 0; }
  bool onBoundary(int v) const { return on_boundary_[static_cast<std::size_t>(v)] != 0; }
  /// The next vertex along the original boundary (kNone inside, kAmbiguous at a pinch).
  int boundaryNext(int v) const { return boundary_next_[static_cast<std::size_t>(v)]; }
  /// The original mesh's twins (the segment walk reads them).
  const FreshArray<int>& originalTwins() const { return original_opp_; }
  std::size_t triangleSlots() const { return alive_.size(); }
  static constexpr int kAmbiguous = -2;

 private:
  void linkOpposites();
  void link(int a, int b) {
    if (a != kNone) opp_[a] = b;
    if (b != kNone) opp_[b] = a;
  }
  const PolarMesh& m_;
  const VertexCorners& corners_;
  FreshArray<int> v_, opp_;
  std::vector<int> vhe_;
  std::vector<char> alive_, locked_, on_boundary_;
  FreshArray<int> original_opp_;
  std::vector<int> boundary_next_;
};

template <class MayWrite>
int CollapseTopology::collapse(int v, int w, const std::vector<int>& hs, std::vector<int>& live, MayWrite&& may_write) {
  int removed = 0;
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
      ++removed;
    } else {
      for (int k = 0; k < 3; ++k) {
        if (v_[3 * t + k] == v) v_[3 * t + k] = w;
      }
      live.push_back(t);
    }
  }
  vhe_[v] = kNone;
  for (int t : live)
    for (int k = 0; k < 3; ++k) {
      const int x = v_[3 * t + k];
      if (may_write(x)) vhe_[x] = 3 * t + k;
    }
  return removed;
}

template <class Keep>
void CollapseTopology::restoreVertexHalfEdges(bool from_original, Keep&& keep) {
  if (from_original) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vhe_.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t x = r.begin(); x < r.end(); ++x) {
        if (!keep(static_cast<int>(x)) || vhe_[x] == kNone) continue;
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
      if (keep(v_[3 * t + k])) vhe_[v_[3 * t + k]] = static_cast<int>(3 * t + k);
  }
}

}  // namespace itmnav::terrain::detail
