// plan(): start and goal located on the ITM, A* (or Dijkstra) with a cost model, the safety
// corridor straightened, a Catmull-Rom spline. Expected outcomes are statuses, never throws
// for them; the optional cancel condition and time limit stop the search.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/planning/cell_locator.h"
#include "itmnav/planning/corridor.h"
#include "itmnav/planning/graph_search.h"

namespace itmnav::planning {

enum class PlanStatus {
  ok, no_path, start_outside_map, goal_outside_map, start_not_traversable, goal_not_traversable, cancelled
};
const char* statusName(PlanStatus s);

struct PlannerOptions {
  CostKind cost = CostKind::footprint;
  AreaTerm area_term = AreaTerm::shape;
  SearchAlgorithm algorithm = SearchAlgorithm::astar;
  Smoothing smoothing = Smoothing::funnel;
  RoverModel rover;
  double start_snap_radius_m = 2.0;  ///< a start in the sensor's blind spot moves to the nearest good cell this close
  double start_snap_max_dz_m = 0.3;  ///< ... and this close in height, when the start has a height (never off a ledge)
  double spline_spacing_m = 0.5;     ///< paper §7
  double time_limit_ms = 0;          ///< 0: none
};

struct PlanStats {
  double cost = 0;
  std::size_t nodes_expanded = 0;
  std::size_t footprints_computed = 0;
  double time_ms = 0;           ///< setup + search + trajectory
  double setup_ms = 0;          ///< locator, clearance map and footprint grid (0 with a reused context)
  double length_m = 0;          ///< along the way-points
  double euclidean_m = 0;       ///< requested start to goal (3D when the start has a height)
  double euclidean_snapped_m = 0;  ///< start as used (after snapping) to goal
  double max_slope_deg = 0;     ///< over the path's cells
  double weighted_slope_deg = 0;///< Eq. 11, area-weighted over the path's cells
};

struct PlanResult {
  PlanStatus status = PlanStatus::no_path;
  std::string message;
  std::vector<int> cells;
  std::vector<double> edge_costs;  ///< per cell of `cells`: the cost of the move into it (0 for the first)
  std::vector<Point> waypoints;  ///< after simplification
  std::vector<Point> spline;
  Smoothing smoothing = Smoothing::none;
  PlanStats stats;
  Point start = Point::Zero(), goal = Point::Zero();  ///< as used (start after snapping)
  std::optional<Point> start_requested;               ///< set when the start was moved
};

/// Plans from `from` to `to` (world frame, z optional: NaN picks the surface under x, y).
/// `cancel` (optional) is polled during the search.
PlanResult plan(const terrain::Itm& itm, const Point& from, const Point& to, const PlannerOptions& options = {},
                const std::function<bool()>& cancel = {});

/// The locator, clearance map and cost model (with its footprint cache) of one ITM, built once
/// and reused over many queries. Edges whose centroid-to-portal-to-centroid path lacks the
/// clearance cost infinity.
struct PlanningContext {
  PlanningContext(const terrain::Itm& itm, const PlannerOptions& options);
  const terrain::Itm& itm;
  PlannerOptions options;
  CellLocator locator;
  ClearanceMap clearance;
  std::unique_ptr<CostModel> cost;
};
PlanResult plan(PlanningContext& context, const Point& from, const Point& to, const std::function<bool()>& cancel = {});

}  // namespace itmnav::planning
