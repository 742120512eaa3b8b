// Internal to terrain: each vertex's corners in a triangle mesh, as CSR (the decimation's
// walks and twin search, the patch merge's "is a-b an edge").
#pragma once

#include <cstddef>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "itmnav/core/types.h"
#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain::detail {

/// Each vertex's corners, i.e. the half-edges leaving it (half-edge 3t + k runs from corner k
/// to corner k + 1 of triangle t), as CSR, and beside each what a walk leaving the vertex and
/// the twin search read: looking each corner's triangle up instead cost a cache miss per
/// corner, most of a walk's time.
struct VertexCorners {
  /// A corner of a vertex: the triangle's next and previous vertices, and the half-edge between
  /// them (opposite the vertex).
  struct Corner {
    Corner() {}  // left unset when `around` is sized: its parallel fill below is the first touch
    Corner(int n, int p, int o) : next(n), prev(p), opposite(o) {}
    int next, prev, opposite;
  };
  explicit VertexCorners(const PolarMesh& m) : VertexCorners(m.vertexCount(), m.mesh.triangles) {}
  VertexCorners(std::size_t nv, const std::vector<Triangle>& triangles) {
    const std::size_t nt = triangles.size();
    first.assign(nv + 1, 0);
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) ++first[t[k] + 1];
    for (std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
    corners.resize(first.back());
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) corners[fill[triangles[t][k]]++] = static_cast<int>(3 * t + k);
    around.resize(corners.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, around.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t c = r.begin(); c < r.end(); ++c) {
        const int h = corners[c], t = h / 3, k = h % 3;
        around[c] = {triangles[t][(k + 1) % 3], triangles[t][(k + 2) % 3], 3 * t + (k + 1) % 3};
      }
    });
  }
  std::vector<int> first, corners;
  std::vector<Corner> around;  ///< per corner, in the order of `corners`
};

}  // namespace itmnav::terrain::detail
