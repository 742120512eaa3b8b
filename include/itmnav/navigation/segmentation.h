// Path segmentation (paper §6): from the global path and the local ITM, the next way-point.
//  - Effective range: 10 m on open terrain, 4 m when the scan is full of shadows. Decided from
//    the scan: the share of an annulus around the rover (inner 1.5 m, outer the open range,
//    sampled every 0.25 m and 2 degrees) that the ITM covers; below `min_coverage` the scan
//    counts as cluttered.
//  - The global path is cut by the circle of that radius around the rover; among the cells
//    with a corner within 1 m of the cut, the largest the rover may stand on is the way-point.
//  - If the local planner cannot reach it (an isolated cell behind a shadow), step back along
//    the global path towards the rover and try again; when the goal is inside the range and
//    reachable, plan to the goal.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/planning/planner.h"

namespace itmnav::navigation {

struct SegmentationOptions {
  double open_range_m = 10;
  double cluttered_range_m = 4;
  double min_coverage = 0.6;        ///< annulus share covered by the ITM below which the scan is cluttered
  double coverage_inner_m = 1.5;
  double search_radius_m = 1.0;     ///< cells with a corner this close to the cut are candidates
  double step_back_m = 0.5;         ///< spacing of the fall-back points along the global path
  double min_leg_m = 1.0;           ///< a way-point closer to the rover than this is not worth a leg
  double level_dz_m = 0.5;          ///< first pass: cells within this height of the global path only
  // The detour (no point of the global path reachable): the scan's reachable cells ranked by
  // the global map's cost-to-goal.
  double detour_min_distance_m = 1.5;  ///< not closer to the rover than this
  double detour_spacing_m = 0.5;       ///< one candidate per bin of this size
  double detour_min_gain = 1.0;        ///< the cell's cost-to-goal at least this much below the rover's
  int detour_max_plans = 12;           ///< plans tried, best-ranked first
};

/// Share of the annulus [inner, outer] around `at` (xy) covered by the ITM, counting only
/// samples where `known` (optional: the global map has terrain there) holds.
double scanCoverage(const planning::CellLocator& locator, const Point& at, double inner, double outer,
                    const std::function<bool(double, double)>& known = {});

/// Where the polyline, walked from its point nearest `from` onwards, first leaves the circle
/// of `radius` around `from`; the polyline's end when it never does. `progress` (in/out) is
/// the index of the segment to start from, so a rover never cuts back to earlier parts.
Point cutPath(const std::vector<Point>& path, const Point& from, double radius, std::size_t* progress = nullptr);

/// The largest cell with a corner within `radius` of `at` on which the rover may stand; -1 if
/// none. When `at` has a height (the global path's), cells within `max_dz` of it come first,
/// so a path along a canyon floor is not traded for the rim above it.
int pickWaypointCell(planning::PlanningContext& context, const Point& at, double radius, double max_dz = 0.5);

struct WaypointChoice {
  bool found = false;
  bool to_goal = false;           ///< the plan ends at the goal itself
  double range_m = 0, coverage = 0;
  Point cut = Point::Zero();      ///< where the global path left the range circle
  Point waypoint = Point::Zero();
  int cell = -1;
  int step_backs = 0;             ///< fall-back points tried before one was reachable
  planning::PlanResult plan;      ///< the local plan to the way-point
  int map_id = -1;                ///< the map (MapStore id) the plan was made on; set by the executive
  int merged_with = -1;           ///< when the plan was made on map_id merged with an earlier map: that map
  std::string message;
};

/// The next way-point and the local plan to it, from the rover at `from` (world frame).
/// What the executive knows beyond the scan: where the global map has terrain (for the
/// coverage) and the global map's cost-to-goal at a point (infinite off the map or where the
/// goal cannot be reached). Both optional.
struct GlobalKnowledge {
  std::function<bool(double, double)> known;
  std::function<double(double, double)> cost_to_goal;
};

/// The next way-point and the local plan to it, by four strategies in turn: (1) the goal when
/// it lies inside the effective range; (2) the global path cut at the range, stepping back
/// along it towards the rover, cells at the path's height; (3) the same at any height; (4)
/// the detour below. When no point of the global path is reachable
/// in this scan (the path dives into a canyon the rover sees only from its rim, say) and the
/// cost-to-goal is given, the fall-back is the reachable cell of the scan with the lowest
/// cost-to-goal that is lower than the rover's own: a detour the global map approves of.
WaypointChoice chooseWaypoint(planning::PlanningContext& context, const std::vector<Point>& global_path, const Point& from,
                              const Point& goal, const SegmentationOptions& options, std::size_t* progress = nullptr,
                              const GlobalKnowledge& global = {});

}  // namespace itmnav::navigation
