#include "itmnav/navigation/resolved_drive.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itmnav::navigation {
namespace {
/// The rover's centre stops this short of the first unresolved route point: the controller's
/// step at full speed and the spline's spacing, on top of the body's reach ahead of its centre.
constexpr double kStopShortM = 0.15;
/// Added to the body's half-diagonal for the room a stop needs to turn on the spot.
constexpr double kTurnMarginM = 0.05;
}  // namespace

double scanElevationStep(const PolarScan& scan) {
  if (!scan.organized()) return std::numeric_limits<double>::quiet_NaN();
  // Each row's elevation (the mean of its returns: a row is one beam, or one tilt of the SICK).
  std::vector<double> sum(static_cast<std::size_t>(scan.rows), 0.0);
  std::vector<int> count(static_cast<std::size_t>(scan.rows), 0);
  for (const PolarSample& s : scan.samples) {
    if (s.row < 0 || s.row >= scan.rows) continue;
    sum[static_cast<std::size_t>(s.row)] += s.elevation;
    ++count[static_cast<std::size_t>(s.row)];
  }
  std::vector<double> steps;
  for (std::size_t r = 1; r < sum.size(); ++r) {
    if (count[r - 1] == 0 || count[r] == 0) continue;  // a row with no returns says nothing of the step
    steps.push_back(std::abs(sum[r] / count[r] - sum[r - 1] / count[r - 1]));
  }
  if (steps.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

std::optional<double> resolvedDriveLimit(const std::vector<Point>& route, double offset_m, const Point& sensor, double elevation_step,
                                         planning::PlanningContext& context, double min_m, double max_m) {
  if (!(elevation_step > 0) || context.options.cost != planning::CostKind::footprint) return std::nullopt;  // no footprintTerms
  if (route.empty() || max_m <= min_m) return min_m;
  const planning::RoverModel& rover = context.options.rover;
  const double tan_step = std::tan(elevation_step);
  std::vector<double> at(route.size(), offset_m);  // the leg's distance when the rover is at route[k]
  for (std::size_t k = 1; k < route.size(); ++k) at[k] = at[k - 1] + (route[k] - route[k - 1]).norm();
  double limit = max_m;
  for (std::size_t k = 0; k < route.size() && at[k] < max_m; ++k) {
    if (at[k] <= min_m) continue;
    const int cell = context.locator.locate(route[k].x(), route[k].y(), route[k].z());
    bool resolved = cell >= 0;
    if (resolved) {
      const double roughness = context.cost->footprintTerms(cell)->roughness_m;
      const double range = (context.itm.centroid[static_cast<std::size_t>(cell)] - sensor).norm() + rover.footprint_radius_m;
      resolved = roughness + range * tan_step <= rover.delta_max_m;
    }
    // The body reaches half its length ahead of the centre (MET seed 4: a rover stopped with
    // its centre 5 cm short of an unresolved footprint had a 8.5 cm rock under its front corner).
    if (!resolved) {
      limit = std::clamp(at[k] - kStopShortM - 0.5 * rover.length_m, min_m, max_m);
      break;
    }
  }
  if (limit >= at.back() - kDriveOnWithinM) return limit;  // the leg drives on to its way-point
  // The next leg may start with a turn on the spot: stop where the body can turn, clear of the
  // hard edges (walls, shadows) by its half-diagonal (MET seed 5: a rover stopped 0.75 m from
  // a 16 cm rock hit it turning round).
  const double room = 0.5 * std::hypot(rover.length_m, rover.width_m) + kTurnMarginM;
  std::size_t k = static_cast<std::size_t>(std::upper_bound(at.begin(), at.end(), limit) - at.begin());
  for (; k-- > 0 && at[k] > min_m;) {
    if (context.clearance.clearance(route[k], route[k], room, room) >= room) return at[k];
  }
  return limit;  // no room anywhere past min_m: there, as it is
}

}  // namespace itmnav::navigation
