// 2D Delaunay triangulation with exact predicates.
//
// Coordinates are snapped to an integer lattice of spacing `quantum` so orientation and in-circle
// tests are exact (64-bit and 128-bit integers): regular grids, collinear and co-circular points
// (every organized LIDAR scan is full of them) never produce folds or overlaps. Points that snap to
// the same lattice node are duplicates: only the first is triangulated.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::terrain {

struct Delaunay2dResult {
  std::vector<Triangle> triangles;  ///< counter-clockwise, indices into the input points
  std::vector<int> duplicate_of;    ///< per input point: -1, or the point it duplicates
};

/// Incremental Delaunay: points inserted in a biased randomized order along a Hilbert curve,
/// each located by a walk and joined in by edge flips (delaunay_2d.cpp). The triangles are
/// the unique Delaunay triangulation under the tie-breaking below, whatever the order of the
/// input; the order in which they are listed is not part of the contract. Fewer than 3
/// distinct or all-collinear points give no triangles.
/// `quantum` must be > 0 and the coordinate span / quantum below 2^29. Co-circular ties are
/// broken by `tie_rank` (default: the point index), so equal ranks on translated copies of
/// the same points give translated copies of the same triangles.
Delaunay2dResult delaunay2d(const std::vector<Eigen::Vector2d>& points, double quantum,
                            const std::vector<int>& tie_rank = {});

}  // namespace itmnav::terrain
