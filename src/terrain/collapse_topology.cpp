#include "collapse_topology.h"

#include <algorithm>

#include <tbb/parallel_for.h>

namespace itmnav::terrain::detail {

CollapseTopology::CollapseTopology(const PolarMesh& m, const VertexCorners& corners) : m_(m), corners_(corners) {
  const std::size_t nv = m.vertexCount(), nt = m.triangleCount();
  fillInParallel(v_, 3 * nt, [&](std::size_t h) { return m.mesh.triangles[h / 3][h % 3]; });
  fillInParallel(opp_, 3 * nt, [](std::size_t) { return kNone; });
  alive_.assign(nt, 1);
  vhe_.assign(nv, kNone);
  locked_.assign(nv, 0);
  linkOpposites();
  on_boundary_.assign(nv, 0);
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
  fillInParallel(original_opp_, opp_.size(), [&](std::size_t h) { return opp_[h]; });
}

void CollapseTopology::linkOpposites() {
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

bool CollapseTopology::star(int v, Star& s) const {
  s.half_edges.clear();
  s.ring.clear();
  s.boundary = false;
  const int start = vhe_[v];
  if (start == kNone) return false;
  // Collect one way round; an interior vertex is done when the walk is back at the start.
  bool closed = false;
  for (int h = start;;) {
    s.half_edges.push_back(h);
    const int o = opp_[prevHalf(h)];
    if (o == start || s.half_edges.size() > 1000) {  // > 1000: cannot happen on a manifold fan
      closed = true;
      break;
    }
    if (o == kNone) break;
    h = o;
  }
  if (!closed) {
    // On the boundary: the part the other way round from the start goes first, so that
    // half_edges.front() is v's first boundary edge.
    s.boundary = true;
    s.back.clear();
    for (int h = start;;) {
      const int o = opp_[h];
      if (o == kNone) break;
      h = nextHalf(o);
      s.back.push_back(h);
      if (s.back.size() > 1000) break;
    }
    s.half_edges.insert(s.half_edges.begin(), s.back.rbegin(), s.back.rend());
  }
  for (int h : s.half_edges) s.ring.push_back(v_[nextHalf(h)]);
  if (s.boundary) s.ring.push_back(v_[prevHalf(s.half_edges.back())]);
  return true;
}

bool CollapseTopology::linkOk(const std::vector<int>& v_ring, int w, bool boundary, Star& scratch) const {
  star(w, scratch);
  int shared = 0;
  for (int a : v_ring) {
    if (a != w && std::find(scratch.ring.begin(), scratch.ring.end(), a) != scratch.ring.end()) ++shared;
  }
  return shared == (boundary ? 1 : 2);
}

std::vector<Triangle> CollapseTopology::liveTriangles() const {
  std::vector<Triangle> out;
  for (std::size_t t = 0; t < alive_.size(); ++t)
    if (alive_[t]) out.emplace_back(v_[3 * t], v_[3 * t + 1], v_[3 * t + 2]);
  return out;
}

}  // namespace itmnav::terrain::detail
