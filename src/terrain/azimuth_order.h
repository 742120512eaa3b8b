// Internal to decimation: a copy of the input mesh with its vertices in azimuth order.
//
// The decimation works in azimuth sectors, and a sector's collapses read the data of its own
// vertices and triangles. In a scan's own order (row by row, as sick360 and ilris3d scans come)
// a sector's vertices are strewn over the whole mesh; in azimuth order they lie together in
// memory. On sick360 and ilris3d scans of MET the decimation took 6-10 % less time so, copy
// included (see DESIGN.md, "Decimation in azimuth order").
#pragma once

#include <vector>

#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain::detail {

struct AzimuthOrder {
  PolarMesh mesh;                ///< the input, vertices renumbered, triangles reordered (no range, no sample)
  std::vector<int> to_input;     ///< per vertex of `mesh`, the input's vertex
  double least = 0, span = 1;    ///< the least azimuth of the vertices with triangles, and greatest - least (> 0)
  /// A vertex's place along the azimuth range, in [0, 1] for the vertices with triangles.
  double position(int v) const { return (mesh.azimuth[v] - least) / span; }
};

/// Vertices in 1,024 equal stretches of the azimuths the triangles use (those without
/// triangles last), in input order within a stretch; triangles by the stretch of their first
/// vertex in the new order, in input order within.
AzimuthOrder azimuthOrder(const PolarMesh& in);

}  // namespace itmnav::terrain::detail
