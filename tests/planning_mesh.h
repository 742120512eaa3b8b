// Terrain meshes built in code for the planning tests: height fields on a regular grid, with
// holes cut out, and independent (brute-force) checks of the planner's geometric promises.
#pragma once

#include <functional>
#include <utility>

#include "itmnav/terrain/itm.h"

namespace itmnav::test {

/// n x n quads of `cell` metres from (0, 0), each split in two, z = height(x, y); triangles
/// whose centroid satisfies `cut` are left out (holes, unseen terrain).
terrain::Itm heightFieldItm(int n, double cell, const std::function<double(double, double)>& height,
                            const std::function<bool(double, double)>& cut = {});

/// A rough random height field (6 m across, 0.2 m quads) with six random round holes.
terrain::Itm randomTerrain(std::uint64_t seed);

/// Segment ab (xy) inside the union of `cells`: the segment is split at every crossing with a
/// cell edge and the midpoint of each piece must lie in some cell. Exact up to `eps`.
bool segmentCoveredBruteForce(const terrain::Itm& itm, const Point& a, const Point& b, const std::vector<int>& cells);

/// The cell nearest to (x, y) in xy (centroids) within `radius` that `accept` takes, and its
/// distance, by brute force; (-1, infinity) when none.
std::pair<int, double> nearestCellBruteForce(const terrain::Itm& itm, double x, double y, double radius,
                                             const std::function<bool(int)>& accept);

/// Smallest xy distance from segment ab to any mesh-boundary edge, by brute force.
double boundaryClearanceBruteForce(const terrain::Itm& itm, const Point& a, const Point& b);

}  // namespace itmnav::test
