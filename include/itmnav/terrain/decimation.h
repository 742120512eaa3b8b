// Paper §4 / Table 1: decimation under a strict error bound.
//
// Half-edge collapses in the scan's (azimuth, elevation) parameter domain, the vertices tried in a
// fixed scrambled order spread evenly over the scan. Every removed point stays assigned to the
// triangle of the current mesh that covers it. A collapse is accepted only if the new triangles
// stay within `max_error_m` of the original (filtered) mesh at every corner of the overlay of the
// two in the parameter plane: the original points inside the new triangles, and the points where
// original edges cross new edges. Between those corners both surfaces are linear, so the bound
// found there holds over the whole of them (DecimationBound says in which sense). Boundary
// vertices (holes, shadows, the frontier) may only slide along the boundary where it is convex or
// straight, and next to the boundary every distance is also taken along the line of sight, so
// the result never covers terrain that was not seen.
#pragma once

#include <cstddef>
#include <string>

#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain {

/// The sense in which the result stays within max_error_m of the filtered mesh.
enum class DecimationBound {
  /// Euclidean, both ways (the default): every filtered point within the bound of the result,
  /// and every point of the result within it of the filtered mesh (so no hole, shadow or
  /// frontier is bridged). At an overlay corner where the new surface is at y, the reverse
  /// distance is bounded by y's distance to the original triangle of each cell the corner
  /// bounds: the distance to one triangle is convex, so over a cell it peaks at a corner.
  both,
  /// Both ways, each distance taken along the sensor's rays (a point of the result and the
  /// measured surface on its own ray): far stricter than the Euclidean distance at grazing
  /// incidence.
  line_of_sight,
  /// Filtered points to the result only (the paper's sense).
  points,
};

/// "both", "line-of-sight", "points".
const char* decimationBoundName(DecimationBound bound);
/// The bound of that name (also "line_of_sight"), or false.
bool parseDecimationBound(const std::string& name, DecimationBound& out);

struct DecimationOptions {
  double max_error_m = 0.015;  ///< paper: 1.5 cm
  double target_ratio = 0.95;  ///< fraction of the triangles to remove (0.8 / 0.9 / 0.95)
  DecimationBound bound = DecimationBound::both;
};

struct DecimationStats {
  std::size_t vertices_in = 0, triangles_in = 0, vertices_out = 0, triangles_out = 0;
  bool reached_target = false;      ///< false: stopped early because the bound forbade more
  /// The largest error found at a filtered point (<= the bound): against its assigned triangle,
  /// in the bound's sense (an upper bound of the distance where the bound is Euclidean).
  double max_assigned_error_m = 0;
};

PolarMesh decimate(const PolarMesh& in, const DecimationOptions& options = {}, DecimationStats* stats = nullptr);

}  // namespace itmnav::terrain
