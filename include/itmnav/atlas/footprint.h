// A map's footprint in the site frame: the ground it covers, seen from above, as closed rings
// (outer outlines and the holes of shadows). A point is covered when the rings wind around it
// (non-zero winding), so terrain seen twice over a fold still counts once, and a hole is a hole
// whichever way its ring turns relative to the outline.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::atlas {

struct Footprint {
  std::vector<std::vector<std::array<double, 2>>> rings;  ///< each closed (last joins first)
  bool empty() const { return rings.empty(); }
  std::size_t vertexCount() const;
  /// Non-zero winding number of the rings around (x, y).
  bool contains(double x, double y) const;
  /// Bytes kept in the database (ring count, then per ring its size and its x, y doubles) and back;
  /// fromBytes throws InvalidArgument on bytes that are not a footprint.
  std::string toBytes() const;
  static Footprint fromBytes(const std::string& bytes);
};

/// The boundary of `mesh` (edges used by one triangle, oriented as their triangle turns)
/// placed in the site by `pose` and projected on x, y: the rings of exactly the ground its
/// triangles cover.
Footprint meshFootprint(const TriangleMesh& mesh, const Pose& pose = Pose::Identity());

/// A rectangle (a DEM's extent).
Footprint boxFootprint(double min_x, double max_x, double min_y, double max_y);

}  // namespace itmnav::atlas
