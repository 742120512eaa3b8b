// Exhaustive geometric checks on polar meshes, used by several test files.
#pragma once

#include <cstddef>

#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::test {

/// Pairs of triangles whose interiors overlap in (azimuth, elevation), seam-aware; triangles
/// that share an edge or a vertex only touch and are not counted. All pairs: small meshes only.
std::size_t countParamOverlapsBrute(const terrain::PolarMesh& m);

/// Exact local conditions for a non-overlapping triangulation of the (azimuth, elevation)
/// domain, fast enough for whole scans: consistently oriented triangles, every edge shared by
/// at most two triangles with opposite directions, the triangles around every interior vertex
/// summing to one full turn, and no two boundary edges crossing. Their total is 0 when valid.
struct EmbeddingDefects {
  std::size_t misoriented = 0, bad_edges = 0, bad_vertex_turns = 0, boundary_crossings = 0;
  std::size_t total() const { return misoriented + bad_edges + bad_vertex_turns + boundary_crossings; }
};
EmbeddingDefects checkEmbedding(const terrain::PolarMesh& m);
/// Triangles not clockwise in (azimuth, elevation), i.e. whose normal does not face the sensor.
std::size_t countMisoriented(const terrain::PolarMesh& m);
/// Edges used by exactly one triangle.
std::size_t countBoundaryEdges(const TriangleMesh& m);
/// Edges used by more than two triangles.
std::size_t countNonManifoldEdges(const TriangleMesh& m);

}  // namespace itmnav::test
