// Paper §4 / Table 1: decimation under a strict error bound.
//
// Half-edge collapses in the scan's (azimuth, elevation) parameter domain, the vertices tried in a
// fixed scrambled order spread evenly over the scan. Every removed point stays assigned to the
// triangle of the current mesh that covers it, and a collapse is accepted only if (1) every point
// of the affected triangles lies within `max_error_m` of its new triangle and (2) so does every
// point where an original edge crosses a new edge, against both triangles on that edge. The
// original surface is linear between those points, so it stays within the bound of the result; with
// `along_line_of_sight` the distances are also taken along the rays, so each point of the result
// has a measured point within the bound on its own ray (the bound holds both ways). Boundary
// vertices (holes, shadows, the frontier) may only slide along the boundary where it is convex or
// straight, so the result never covers terrain that was not seen.
#pragma once

#include <cstddef>

#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain {

struct DecimationOptions {
  double max_error_m = 0.015;  ///< paper: 1.5 cm
  double target_ratio = 0.95;  ///< fraction of the triangles to remove (0.8 / 0.9 / 0.95)
  /// Also bound every error along the line of sight (always done next to the boundary).
  /// This makes the bound hold both ways: each point of the result then has a measured point
  /// within max_error_m on its own ray. Off, only points-to-mesh is guaranteed (the paper's
  /// sense), and grazing terrain decimates much further.
  bool along_line_of_sight = true;
};

struct DecimationStats {
  std::size_t vertices_in = 0, triangles_in = 0, vertices_out = 0, triangles_out = 0;
  bool reached_target = false;      ///< false: stopped early because the bound forbade more
  double max_assigned_error_m = 0;  ///< largest point-to-assigned-triangle distance (<= bound)
};

PolarMesh decimate(const PolarMesh& in, const DecimationOptions& options = {}, DecimationStats* stats = nullptr);

}  // namespace itmnav::terrain
