#include "itmnav/navigation/segmentation.h"

#include "itmnav/core/planar.h"
#include "itmnav/core/xy_bins.h"

#include <algorithm>
#include <cmath>

namespace itmnav::navigation {
namespace {

/// Where along ab (t in [0, 1]) the segment leaves the circle (c, r), if it does.
std::optional<double> leaveCircle(const Point& a, const Point& b, const Point& c, double r) {
  const Eigen::Vector2d d(b.x() - a.x(), b.y() - a.y()), f(a.x() - c.x(), a.y() - c.y());
  const double A = d.squaredNorm(), B = 2 * f.dot(d), C = f.squaredNorm() - r * r;
  if (A <= 0) return std::nullopt;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return std::nullopt;
  const double t = (-B + std::sqrt(disc)) / (2 * A);  // the exit root
  if (t < 0 || t > 1) return std::nullopt;
  return t;
}

}  // namespace

double scanCoverage(const planning::CellLocator& locator, const Point& at, double inner, double outer,
                    const std::function<bool(double, double)>& known) {
  int hits = 0, samples = 0;
  for (double rho = inner; rho <= outer + 1e-9; rho += 0.25)
    for (int a = 0; a < 180; ++a) {
      const double t = a * M_PI / 90;
      const double x = at.x() + rho * std::cos(t), y = at.y() + rho * std::sin(t);
      if (known && !known(x, y)) continue;
      ++samples;
      hits += locator.locate(x, y) >= 0;
    }
  return samples ? double(hits) / samples : 0.0;
}

Point cutPath(const std::vector<Point>& path, const Point& from, double radius, std::size_t* progress) {
  if (path.empty()) return from;
  if (path.size() == 1) return path.front();
  // Nearest segment to the rover, from `progress` on.
  std::size_t start = progress ? std::min(*progress, path.size() - 2) : 0, nearest = start;
  double best = 1e300;
  for (std::size_t k = start; k + 1 < path.size(); ++k) {
    const Eigen::Vector2d a = path[k].head<2>(), b = path[k + 1].head<2>(), p = from.head<2>();
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * (b - a) - p).norm();
    if (d < best) {
      best = d;
      nearest = k;
    }
  }
  if (progress) *progress = nearest;
  for (std::size_t k = nearest; k + 1 < path.size(); ++k) {
    if (xyDistance(path[k + 1], from) < radius) continue;
    if (const auto t = leaveCircle(path[k], path[k + 1], from, radius)) return path[k] + *t * (path[k + 1] - path[k]);
  }
  if (best >= radius) {  // the rover is further off the path than the radius: head back to it
    const Eigen::Vector2d a = path[nearest].head<2>(), b = path[nearest + 1].head<2>(), p = from.head<2>();
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    return path[nearest] + t * (path[nearest + 1] - path[nearest]);
  }
  return path.back();
}

int pickWaypointCell(planning::PlanningContext& ctx, const Point& at, double radius, double max_dz) {
  const terrain::Itm& itm = ctx.itm;
  int best = -1, best_level = -1;  // any height; within max_dz of the path
  // Candidates: cells with a corner within `radius`; their centroids lie within radius + size.
  for (int c : ctx.locator.cellsNear(at.x(), at.y(), radius + 2.0)) {
    bool near = false;
    for (int k = 0; k < 3 && !near; ++k) near = xyDistance(itm.mesh.vertices[itm.mesh.triangles[c][k]], at) <= radius;
    if (!near) continue;
    const bool level = std::isfinite(at.z()) && std::abs(itm.centroid[c].z() - at.z()) <= max_dz;
    const bool better = best < 0 || itm.area[c] > itm.area[best];
    const bool better_level = level && (best_level < 0 || itm.area[c] > itm.area[best_level]);
    if (!better && !better_level) continue;
    if (!ctx.cost->cellTraversable(c)) continue;
    if (better) best = c;
    if (better_level) best_level = c;
  }
  return best_level >= 0 ? best_level : best;
}

namespace {

/// Strategy 1: the goal inside the range. Plan to it, or, when the rover may not stand on it,
/// to the nearest cell within the search radius it may stand on.
bool planToGoalInRange(planning::PlanningContext& ctx, const Point& from, const Point& goal, const SegmentationOptions& o,
                       WaypointChoice& w) {
  if (xyDistance(goal, from) > w.range_m) return false;
  w.plan = planning::plan(ctx, from, goal);
  if (w.plan.status == planning::PlanStatus::goal_not_traversable || w.plan.status == planning::PlanStatus::goal_outside_map) {
    for (int c : ctx.locator.cellsNear(goal.x(), goal.y(), o.search_radius_m)) {
      if (!ctx.cost->cellTraversable(c)) continue;
      w.plan = planning::plan(ctx, from, ctx.itm.centroid[c]);
      if (w.plan.status == planning::PlanStatus::ok) w.message = "the goal is not traversable: heading for the nearest safe cell";
      break;
    }
  }
  if (w.plan.status != planning::PlanStatus::ok) return false;
  w.found = w.to_goal = true;
  w.cut = w.waypoint = w.plan.goal;
  return true;
}

/// The cut, then points back along the global path towards the rover, `step_back_m` apart.
std::vector<Point> stepBackCandidates(const std::vector<Point>& path, const Point& from, const Point& cut, std::size_t first_segment,
                                      const SegmentationOptions& o) {
  std::vector<Point> candidates{cut};
  std::vector<Point> back;  // the path from the nearest segment to the cut
  back.push_back(from);
  for (std::size_t j = first_segment + 1; j < path.size() && xyDistance(path[j], from) < xyDistance(cut, from) + 1e-9; ++j)
    back.push_back(path[j]);
  back.push_back(cut);
  for (std::size_t j = back.size() - 1; j > 0; --j) {
    const Point a = back[j], b = back[j - 1];
    const double len = xyDistance(a, b);
    for (double s = o.step_back_m; s < len; s += o.step_back_m) candidates.push_back(a + (b - a) * (s / len));
    candidates.push_back(b);
  }
  return candidates;
}

/// Strategy 2 and 3: a cell at a candidate point of the global path that the rover can reach.
/// Pass 1 takes cells at the global path's height only (a rim above the path's canyon floor is
/// not the path); pass 2 (strategy 3) any height.
bool waypointOnGlobalPath(planning::PlanningContext& ctx, const std::vector<Point>& candidates, const Point& from,
                          const SegmentationOptions& o, WaypointChoice& w) {
  for (const bool level_only : {true, false}) {
    for (const Point& at : candidates) {
      if (xyDistance(at, from) < o.min_leg_m) break;  // too close to be worth a leg
      const int cell = pickWaypointCell(ctx, at, o.search_radius_m, level_only ? o.level_dz_m : INFINITY);
      if (cell < 0 || (level_only && !(std::abs(ctx.itm.centroid[cell].z() - at.z()) <= o.level_dz_m))) {
        ++w.step_backs;
        continue;
      }
      const Point target = ctx.itm.centroid[cell];
      w.plan = planning::plan(ctx, from, target);
      if (w.plan.status == planning::PlanStatus::ok) {
        w.found = true;
        w.cell = cell;
        w.waypoint = target;
        return true;
      }
      ++w.step_backs;
    }
  }
  return false;
}

/// Strategy 4: the cell of this scan, within the range, that the global map likes best. Only
/// cells the rover can reach count: one search over the scan from the rover's cell (the nearest
/// it may stand on) outwards, in the direction the rover drives, instead of plans to the
/// best-ranked cells one by one, which on a ridge all lay beyond a step.
bool detourByGlobalCost(planning::PlanningContext& ctx, const Point& from, const SegmentationOptions& o, const GlobalKnowledge& global,
                        WaypointChoice& w) {
  if (!global.cost_to_goal) return false;
  const double here = global.cost_to_goal(from.x(), from.y());
  const auto start =
      ctx.locator.nearestCell(from.x(), from.y(), ctx.options.start_snap_radius_m, [&](int c) { return ctx.cost->cellTraversable(c); });
  std::vector<double> from_rover;
  if (start.first >= 0) from_rover = planning::costFromStart(ctx.itm, *ctx.cost, start.first);
  std::vector<std::pair<double, int>> ranked;
  // One candidate per bin of detour_spacing_m, bins aligned to multiples of it.
  const double spacing = o.detour_spacing_m, reach = w.range_m + spacing;
  Bounds area;
  area.add(Point(std::floor((from.x() - reach) / spacing) * spacing, std::floor((from.y() - reach) / spacing) * spacing, 0));
  area.add(Point(from.x() + reach, from.y() + reach, 0));
  XyBinSet bins(XyGrid::covering(area, spacing));
  for (int c : ctx.locator.cellsNear(from.x(), from.y(), w.range_m)) {
    const Point& q = ctx.itm.centroid[c];
    if (xyDistance(q, from) < o.detour_min_distance_m || bins.contains(q)) continue;
    if (!from_rover.empty() && !std::isfinite(from_rover[c])) continue;
    const double v = global.cost_to_goal(q.x(), q.y());
    if (!(v < here - o.detour_min_gain) || !ctx.cost->cellTraversable(c)) continue;
    bins.insert(q);
    ranked.emplace_back(v, c);
  }
  std::sort(ranked.begin(), ranked.end());
  for (std::size_t k = 0; k < ranked.size() && static_cast<int>(k) < o.detour_max_plans; ++k) {
    w.plan = planning::plan(ctx, from, ctx.itm.centroid[ranked[k].second]);
    if (w.plan.status != planning::PlanStatus::ok) continue;
    w.found = true;
    w.cell = ranked[k].second;
    w.waypoint = ctx.itm.centroid[w.cell];
    w.message = "detour: no point of the global path reachable, heading for the scan's cell with the lowest global cost-to-goal";
    return true;
  }
  return false;
}

}  // namespace

WaypointChoice chooseWaypoint(planning::PlanningContext& ctx, const std::vector<Point>& path, const Point& from,
                              const Point& goal, const SegmentationOptions& o, std::size_t* progress,
                              const GlobalKnowledge& global) {
  WaypointChoice w;
  w.coverage = scanCoverage(ctx.locator, from, o.coverage_inner_m, o.open_range_m, global.known);
  w.range_m = w.coverage >= o.min_coverage ? o.open_range_m : o.cluttered_range_m;
  if (planToGoalInRange(ctx, from, goal, o, w)) return w;
  w.cut = cutPath(path, from, w.range_m, progress);
  const std::vector<Point> candidates = stepBackCandidates(path, from, w.cut, progress ? *progress : 0, o);
  if (waypointOnGlobalPath(ctx, candidates, from, o, w)) return w;
  if (detourByGlobalCost(ctx, from, o, global, w)) return w;
  w.message = "no way-point on the global path within " + std::to_string(w.range_m) + " m is reachable in this scan";
  return w;
}

}  // namespace itmnav::navigation
