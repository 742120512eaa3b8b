// Paper §4: the three filters that remove shadow and frontier triangles of a polar mesh.
#pragma once

#include <cstddef>

#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain {

/// Defaults chosen on simulated sick360 scans of the MET preset against the true surface
/// (`itmnav experiment filters` re-runs that measurement).
struct FilterOptions {
  /// Closest / farthest vertex range below this: the triangle spans a depth jump (a shadow).
  double min_range_ratio = 0.8;
  /// Perimeter above this (metres): too coarse to trust (the frontier of the scan).
  double max_perimeter_m = 3.0;
  /// Angle between the triangle's normal and the line of sight above this (degrees): seen
  /// edge-on, i.e. the surface connecting an occluder to what lies behind it.
  double max_incidence_deg = 88.0;
};

/// Triangles removed by each filter; a triangle failing several is counted once, under the
/// first in the order range ratio, perimeter, incidence.
struct FilterStats {
  std::size_t range_ratio = 0, perimeter = 0, incidence = 0;
  std::size_t kept = 0;
};

/// Keeps the triangles that pass all three filters (vertices used by none are dropped).
PolarMesh filterArtifacts(const PolarMesh& in, const FilterOptions& options = {},
                          FilterStats* stats = nullptr);

}  // namespace itmnav::terrain
