// The irregular triangular mesh as the planner reads it: the mesh, triangle adjacency across
// shared edges, and per-cell centroid, area, unit normal and slope.
#pragma once

#include <array>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::terrain {

struct Itm {
  TriangleMesh mesh;
  Vector up = Vector::UnitZ();               ///< gravity "up" in the mesh's frame
  std::vector<std::array<int, 3>> neighbours; ///< per triangle, across edge k (vertex k -> k+1); -1 on the boundary
  std::vector<Point> centroid;
  std::vector<double> area;                   ///< square metres
  std::vector<Vector> normal;                 ///< unit, oriented to point up (normal.dot(up) >= 0)
  std::vector<double> slope;                  ///< radians between the normal and `up`

  std::size_t cellCount() const { return mesh.triangles.size(); }
};

/// Builds adjacency and cell properties. Edges shared by more than two triangles are treated
/// as boundaries. Throws InvalidArgument on an out-of-range vertex index.
Itm buildItm(TriangleMesh mesh, const Vector& up = Vector::UnitZ());

/// Writes slope (degrees), area and normal as face attributes of a copy of the mesh.
TriangleMesh itmWithAttributes(const Itm& itm);
/// The same face attributes computed straight from a mesh (no adjacency): what is written.
TriangleMesh withCellAttributes(TriangleMesh mesh, const Vector& up = Vector::UnitZ());

}  // namespace itmnav::terrain
