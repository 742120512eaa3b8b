// From cells to a trajectory (paper §5): the safety corridor is the path's cells; the path is
// straightened inside it while keeping half the rover's width from "hard" edges, those that
// border unseen terrain (mesh boundary: shadows, frontier) or a wall cell. All tests are in the
// xy-plane: the rover's footprint is what must stay clear.
#pragma once

#include <vector>

#include "itmnav/core/xy_bins.h"
#include "itmnav/planning/rover.h"
#include "itmnav/terrain/itm.h"

namespace itmnav::planning {

/// The hard edges of an ITM, binned for segment-distance queries.
class ClearanceMap {
 public:
  ClearanceMap(const terrain::Itm& itm, const RoverModel& rover);
  /// Smallest xy distance from segment ab to a hard edge, or `limit` when none is closer. With
  /// `stop_below` > 0 it may return any value < stop_below as soon as it knows the answer is.
  /// Edges of boundary loop `ignored_loop` (see loopNear) do not count; `nearest_edge`, when
  /// given, gets the index of the edge at the returned distance (unchanged when none is nearer
  /// than the limit).
  double clearance(const Point& a, const Point& b, double limit, double stop_below = 0, int ignored_loop = kNoLoop,
                   int* nearest_edge = nullptr) const;
  /// The boundary loop of the hard edge nearest to p within `limit` (a blind spot's rim, for a
  /// point inside it); kNoLoop when that edge borders a wall cell or none is that near.
  int loopNear(const Point& p, double limit) const;
  static constexpr int kNoLoop = -1;
  bool clear(const Point& a, const Point& b, double needed) const { return clearance(a, b, needed, needed) >= needed; }
  /// A lower bound of the clearance anywhere in the bin holding (x, y), capped at `limit`;
  /// cached per bin (the limit of the first call is kept).
  double binClearance(double x, double y, double limit) const;
  /// Whether vertex `v` ends a hard edge.
  bool hardVertex(int v) const { return hard_vertex_[v] != 0; }
  std::size_t hardEdgeCount() const { return edges_.size(); }

 private:
  std::vector<std::array<Point, 2>> edges_;
  std::vector<int> edge_loop_;  ///< per edge, its boundary loop's id (a vertex index), or kNoLoop for wall edges
  std::vector<char> hard_vertex_;
  XyBinIndex index_;  ///< bin -> hard edges whose xy box overlaps it
  mutable std::vector<double> bin_clearance_;  // NaN until asked
};

/// Whether segment ab (xy) lies inside the union of the given cells, up to `eps` metres.
bool segmentInsideCells(const terrain::Itm& itm, const Point& a, const Point& b, const std::vector<int>& cells,
                        double eps = 1e-9);

/// The midpoint of the edge cells i and j share. Pre-condition: they are neighbours.
Point portalMidpoint(const terrain::Itm& itm, int i, int j);

enum class Smoothing { none, greedy, funnel };
Smoothing parseSmoothing(const std::string& name);
const char* smoothingName(Smoothing s);

struct CorridorPath {
  std::vector<Point> points;
  Smoothing used = Smoothing::none;  ///< funnel falls back to greedy when a funnel segment fails the checks
};

/// The raw path (start, the centroids joined through the midpoints of the shared edges, goal),
/// then: `greedy`, the paper's way-point removal while the straight segment stays inside the
/// corridor with clearance; or `funnel`, the shortest path through the shared edges narrowed by
/// half the width at hard vertices, each segment checked the same way.
/// Pre-condition: start lies in cells.front() and goal in cells.back().
CorridorPath corridorPath(const terrain::Itm& itm, const ClearanceMap& clearance, const std::vector<int>& cells,
                          const Point& start, const Point& goal, double half_width, Smoothing smoothing);

/// Centripetal Catmull-Rom spline through `points`, resampled every `spacing` metres along it
/// (first and last points kept).
std::vector<Point> catmullRom(const std::vector<Point>& points, double spacing = 0.5);

/// The spline the rover drives: catmullRom through `waypoints`, its control spacing halved (at
/// most twice; the samples then come as often) until every piece keeps `clearance` from the
/// hard edges; else the polyline itself, sampled every `spacing`. The polyline keeps the clearance (corridorPath), but a
/// spline rounding a corner that hugs an obstacle at exactly the clearance dips inside it
/// (by up to 4.4 cm on random terrains, measured).
std::vector<Point> clearSpline(const ClearanceMap& map, const std::vector<Point>& waypoints, double spacing, double clearance);

}  // namespace itmnav::planning
