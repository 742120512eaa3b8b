// Paper §8, Fig. 14: registered scans merged into one ITM in which each fills the others' shadows.
//
// The scans' filtered meshes are placed in a common z-up frame. Where several scans saw the same
// ground, the points of the scan whose sensor stands nearest (in x, y: the denser, more accurate
// view) are kept and the others' dropped, so two noisy surfaces never interleave. The kept points
// are triangulated by a 2D Delaunay in x, y (terrain seen from above: the merged ITM is a height
// field, as the planner reads it), made to follow the edges of each scan's seen ground by
// splitting those it misses (a conforming Delaunay triangulation), and a triangle is kept only when the ground the scans saw
// holds it entirely (terrain::uncoveredArea, exact up to rounding): no surface where every scan
// saw shadow or nothing. The result is decimated by the scan pipeline's decimation under the same bound,
// taken against every kept point, its parameter plane being x, y.
#pragma once

#include <cstddef>
#include <vector>

#include "itmnav/core/types.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain {

struct MergeSource {
  TriangleMesh mesh;               ///< a scan's filtered mesh (its points and the ground it saw), in its own frame
  Pose pose = Pose::Identity();    ///< its frame -> the common frame (whose z is up); its origin is the sensor
};

struct MergeOptions {
  DecimationOptions decimation;
  bool decimate = true;            ///< false: `merged` is the filtered merge (for a mesh used once, not kept)
  double quantum_m = 1e-4;         ///< points closer than this in x and y are one (the first kept)
};

struct MergeSourceStats {
  std::size_t points = 0;          ///< vertices of its filtered mesh
  std::size_t points_kept = 0;     ///< of them in the merged mesh before decimation
  std::size_t vertices_out = 0;    ///< of the merged ITM's vertices, those from this scan
};

struct MergeStats {
  std::vector<MergeSourceStats> sources;
  std::size_t points = 0;                 ///< kept points triangulated (with those inserted)
  std::size_t points_inserted = 0;        ///< midpoints of outline edges, so the triangulation follows them
  std::size_t duplicates = 0;             ///< of them dropped as one with another in x, y
  std::size_t triangles_delaunay = 0;
  std::size_t triangles_unseen = 0;       ///< dropped: part of them lies on ground no scan saw
  std::size_t triangles_filtered = 0;     ///< kept, before decimation
  DecimationStats decimation;
  double time_ms = 0;
};

struct MergeResult {
  /// The merged mesh before and after decimation. Vertices lie in a frame high above the ground
  /// (sensor_pose places it in the common frame: worldFrameMesh gives common coordinates); the
  /// parameter plane (azimuth, elevation) is x and y scaled; `sample` indexes the kept points.
  PolarMesh filtered, merged;
  std::vector<int> source;   ///< per vertex of `merged`: the index of the source it came from
  MergeStats stats;
};

/// The part of a source near a point: its triangles with a corner within `radius` of `centre`
/// in x, y (both in the common frame), in the source's own frame, unused vertices dropped.
/// To merge only where another scan is needed (a blind spot) instead of all of both.
MergeSource cropSource(const MergeSource& source, const Point& centre, double radius);

/// Throws InvalidArgument when there is no source or the options are out of range.
MergeResult mergeScans(const std::vector<MergeSource>& sources, const MergeOptions& options = {});

}  // namespace itmnav::terrain
