// How far a leg may drive on ground its scan resolved (issue 18, "fewer stops"). Far returns
// are sparse: between two rows of a scan a rock's top can hide up to r * tan(elevation step)
// at range r (the SICK's 0.33 degrees: 2.9 cm at 5 m, 4.6 cm at 8 m), so a 9 cm rock seen
// from 8 m can show 6 cm of itself and pass the planner's roughness limit. A leg drives on
// only as far as every footprint on its route would still pass that limit with the hidden
// height added; where one would not, it stops before it and scans again, from closer.
#pragma once

#include <optional>
#include <vector>

#include "itmnav/core/types.h"
#include "itmnav/planning/planner.h"

namespace itmnav::navigation {

/// A leg this close to the end of its route drives on to it (its way-point) rather than stop
/// for a scan, whatever its drive limit.
constexpr double kDriveOnWithinM = 1.0;

/// The median elevation step between adjacent rows of an organized scan (radians); NaN when
/// the scan is not organized or has fewer than two rows with returns (then the hidden height
/// is unknown).
double scanElevationStep(const PolarScan& scan);

/// How far (the leg's own count of distance driven) the leg may drive along `route` (its
/// spline, world frame), whose first point the rover reaches after `offset_m` of driving: at
/// least `min_m`, at most `max_m`. From `min_m` on, each route point's cell must be resolved,
/// roughness + (range + footprint radius) * tan(step) <= the rover's delta_max_m, its range
/// measured from `sensor` (world); the limit stops a control step's reach before the first
/// point that is not, or has no cell. A stop before the route's last metre is moved back to
/// the nearest route point past `min_m` where the body can turn on the spot (its half-diagonal
/// and 5 cm clear of hard edges). `context` is the plan's, on the scan's own ITM. Nullopt
/// when the resolution is unknown (no elevation step, or not the footprint cost).
std::optional<double> resolvedDriveLimit(const std::vector<Point>& route, double offset_m, const Point& sensor, double elevation_step,
                                         planning::PlanningContext& context, double min_m, double max_m);

}  // namespace itmnav::navigation
