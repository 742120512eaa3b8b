// Paper §4 / Table 1: decimation under a strict error bound.
//
// Half-edge collapses in the scan's (azimuth, elevation) parameter domain, cheapest first. Every
// removed point stays assigned to a triangle of the current mesh that covers it, and a collapse
// is accepted only if every point of the affected triangles lies within `max_error_m` of its
// new triangle (3D point-to-triangle distance): the bound is checked, never assumed. Boundary
// vertices (holes, shadows, the frontier) may only slide along the boundary where it is convex
// or straight, so the mesh never grows over terrain that was not seen.
#pragma once

#include <cstddef>

#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain {

struct DecimationOptions {
  double max_error_m = 0.015;  ///< paper: 1.5 cm
  double target_ratio = 0.95;  ///< fraction of the triangles to remove (0.8 / 0.9 / 0.95)
};

struct DecimationStats {
  std::size_t vertices_in = 0, triangles_in = 0, vertices_out = 0, triangles_out = 0;
  bool reached_target = false;      ///< false: stopped early because the bound forbade more
  double max_assigned_error_m = 0;  ///< largest point-to-assigned-triangle distance (<= bound)
};

PolarMesh decimate(const PolarMesh& in, const DecimationOptions& options = {}, DecimationStats* stats = nullptr);

}  // namespace itmnav::terrain
