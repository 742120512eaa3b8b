// Paper §4: a 2D Delaunay triangulation of (azimuth, elevation), each vertex then placed in 3D
// by its range. Shadows stay open because nothing is interpolated across missing returns.
#pragma once

#include <string>

#include "itmnav/core/types.h"
#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain {

struct TriangulationOptions {
  /// Directions closer than this (radians, on both axes) are the same direction.
  double direction_quantum_rad = 1e-6;
  /// Which of several returns in one direction (vegetation, multi-echo) is kept:
  ///   "all-nearest" (default) and "first": the nearest (the first echo to arrive): an obstacle
  ///     in front is never hidden by the ground behind it;
  ///   "last": the farthest (under grass or a canopy, the last echo is the ground);
  ///   "strongest": the highest intensity (the nearer of equals).
  /// Files without return numbers give the same result for "first" and "all-nearest".
  std::string returns = "all-nearest";
  /// "auto": the O(n) grid path when the scan is organized with constant angular steps
  /// (after de-staggering rows) or, exported as a point list, was taken on fixed angular steps
  /// (the grid is recovered from the directions), else the general Delaunay. "grid" or "delaunay" force one.
  std::string method = "auto";
};

struct TriangulationStats {
  std::string method;              ///< "grid" or "delaunay"
  std::size_t duplicates_merged = 0;  ///< returns dropped because another in their direction was kept
  std::string returns;               ///< the rule that chose among them (TriangulationOptions::returns)
  bool full_turn = false;
  std::string grid_rejected;       ///< why "auto" did not take the grid path, if it did not
  /// When an unorganized scan's fixed-step grid was recovered (then the grid path ran): its
  /// rows, columns and steps; empty otherwise (grid_rejected then says why not).
  std::string grid_recovered;
};

/// Triangles are oriented so their normals face the sensor. Throws InvalidArgument on an
/// empty scan or unknown method.
PolarMesh triangulatePolar(const PolarScan& scan, const TriangulationOptions& options = {},
                           TriangulationStats* stats = nullptr);

}  // namespace itmnav::terrain
