#include "itmnav/planning/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/core.h>

#include "itmnav/core/planar.h"

namespace itmnav::planning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The trajectory constraint folded into the search: the way from centroid i through the
/// shared edge's midpoint to centroid j keeps half the rover width from hard edges, so the raw
/// path (and hence every straightened path) has the clearance.
class ClearedCost : public CostModel {
 public:
  ClearedCost(std::unique_ptr<CostModel> inner, const terrain::Itm& itm, const ClearanceMap& clearance, double half_width)
      : inner_(std::move(inner)), itm_(itm), clearance_(clearance), half_width_(half_width) {}
  double edgeCost(int i, int j) override { return cleared(i, j) ? inner_->edgeCost(i, j) : kInf; }
  EdgeTerms edgeTerms(int i, int j) override {
    EdgeTerms t = inner_->edgeTerms(i, j);
    t.cleared = cleared(i, j);
    if (!t.cleared) t.cost = kInf;
    return t;
  }
  bool cellTraversable(int cell) override { return centroidClearance(cell) >= half_width_ && inner_->cellTraversable(cell); }
  std::size_t footprintsComputed() const override { return inner_->footprintsComputed(); }
  std::optional<FootprintTerms> footprintTerms(int cell) override { return inner_->footprintTerms(cell); }

 private:
  bool cleared(int i, int j) {
    const double ci = centroidClearance(i), cj = centroidClearance(j);
    if (ci < half_width_ || cj < half_width_) return false;  // both segments end at a centroid
    const Point m = portalMidpoint(itm_, i, j);
    // Clearance is 1-Lipschitz: a centroid with margin to spare clears any segment shorter than
    // the margin without a query.
    const bool quick = ci >= half_width_ + (m - itm_.centroid[i]).head<2>().norm() &&
                       cj >= half_width_ + (m - itm_.centroid[j]).head<2>().norm();
    return quick || (clearance_.clear(itm_.centroid[i], m, half_width_) && clearance_.clear(m, itm_.centroid[j], half_width_));
  }
  double centroidClearance(int c) {
    if (std::isnan(centroid_clearance_[c])) {
      const Point& p = itm_.centroid[c];
      // A corner on a hard edge closer than half the width settles it without a query (the
      // clearance is at most that distance); every cell on the blind spot's rim is such a cell.
      for (int k = 0; k < 3; ++k) {
        const int v = itm_.mesh.triangles[c][k];
        const double d = xyDistance(p, itm_.mesh.vertices[v]);
        if (clearance_.hardVertex(v) && d < half_width_) return centroid_clearance_[c] = d;
      }
      // Clearance is 1-Lipschitz: a neighbour known to lie closer than half the width to a hard
      // edge (values below it are distances to an edge found, upper bounds) settles this cell
      // when the step between the centroids does not make up the difference. The blind spot's
      // rim band, asked outwards from the mast when a start is snapped, falls this way.
      // Values from half the width up are lower bounds, and one less the step settles this cell
      // the other way when it stays above half the width.
      double lower = 0;
      for (int k = 0; k < 3; ++k) {
        const int nb = itm_.neighbours[c][k];
        if (nb < 0 || std::isnan(centroid_clearance_[nb])) continue;
        const double step = xyDistance(p, itm_.centroid[nb]);
        if (centroid_clearance_[nb] < half_width_) {
          if (centroid_clearance_[nb] + step < half_width_) return centroid_clearance_[c] = centroid_clearance_[nb] + step;
        } else {
          lower = std::max(lower, centroid_clearance_[nb] - step);
        }
      }
      if (lower >= half_width_) return centroid_clearance_[c] = lower;
      const double bound = clearance_.binClearance(p.x(), p.y(), half_width_ + kMargin);
      centroid_clearance_[c] = bound >= half_width_ + kMargin ? bound : clearance_.clearance(p, p, half_width_ + kMargin, half_width_);
    }
    return centroid_clearance_[c];
  }
  static constexpr double kMargin = 0.1;  // clearance looked up to half width + this
  std::unique_ptr<CostModel> inner_;
  const terrain::Itm& itm_;
  const ClearanceMap& clearance_;
  double half_width_;
  std::vector<double> centroid_clearance_ = std::vector<double>(itm_.cellCount(), std::nan(""));
};

std::optional<double> heightHint(const Point& p) {
  return std::isfinite(p.z()) ? std::optional<double>(p.z()) : std::nullopt;
}

void fillStats(PlanResult& r, const terrain::Itm& itm) {
  double area = 0, weighted = 0, worst = 0;
  for (int c : r.cells) {
    area += itm.area[c];
    weighted += itm.area[c] * itm.slope[c];  // Eq. 11
    worst = std::max(worst, itm.slope[c]);
  }
  r.stats.max_slope_deg = worst * 180 / M_PI;
  r.stats.weighted_slope_deg = area > 0 ? weighted / area * 180 / M_PI : 0;
  r.stats.length_m = 0;
  for (std::size_t k = 1; k < r.waypoints.size(); ++k) r.stats.length_m += (r.waypoints[k] - r.waypoints[k - 1]).norm();
}

}  // namespace

const char* statusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::ok: return "ok";
    case PlanStatus::no_path: return "no_path";
    case PlanStatus::start_outside_map: return "start_outside_map";
    case PlanStatus::goal_outside_map: return "goal_outside_map";
    case PlanStatus::start_not_traversable: return "start_not_traversable";
    case PlanStatus::goal_not_traversable: return "goal_not_traversable";
    case PlanStatus::cancelled: return "cancelled";
  }
  return "?";
}

PlanningContext::PlanningContext(const terrain::Itm& itm_in, const PlannerOptions& o)
    : itm(itm_in), options((validateRover(o.rover), o)), locator(itm_in), clearance(itm_in, o.rover),
      cost(std::make_unique<ClearedCost>(makeCostModel(o.cost, itm_in, o.rover, o.area_term), itm_in, clearance, o.rover.halfWidth())) {}

PlanResult plan(const terrain::Itm& itm, const Point& from, const Point& to, const PlannerOptions& options,
                const std::function<bool()>& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanningContext context(itm, options);
  const double setup = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  PlanResult r = plan(context, from, to, cancel);
  r.stats.setup_ms = setup;
  r.stats.time_ms += setup;
  return r;
}

PlanResult plan(PlanningContext& ctx, const Point& from, const Point& to, const std::function<bool()>& cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  const terrain::Itm& itm = ctx.itm;
  const PlannerOptions& o = ctx.options;
  const double hw = o.rover.halfWidth();
  PlanResult r;
  auto finish = [&](PlanStatus s, std::string message) {
    r.status = s;
    r.message = std::move(message);
    r.stats.footprints_computed = ctx.cost->footprintsComputed();
    r.stats.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  r.stats.euclidean_m = std::hypot(to.x() - from.x(), to.y() - from.y());

  // Start: on a good cell, or moved to a good cell within the snap radius (the scan origin
  // usually sits in the sensor's blind spot under the mast).
  int start = ctx.locator.locate(from.x(), from.y(), heightHint(from));
  Point start_point = start >= 0 ? pointOnCell(itm, start, from.x(), from.y()) : from;
  const bool start_ok = start >= 0 && ctx.cost->cellTraversable(start) && ctx.clearance.clear(start_point, itm.centroid[start], hw);
  SearchStarts starts;
  std::pair<int, double> nearest(-1, kInf);  // the nearest candidate when the start is snapped
  double reach = o.start_snap_radius_m;      // how far candidates go (read by the search below)
  if (start_ok) {
    starts.cells = {{start, 0.0}};
  } else {
    // Every cell near the start is a candidate, entered at ten times its distance (a snap must
    // not become a free jump towards the goal): the search takes the nearest one that leads on,
    // not a nearer one in an isolated pocket, and asks whether the rover may stand on a
    // candidate only when it gets there. A usable candidate lies no nearer than the nearest
    // traversable one, at d0, so it costs 10 d >= d + 9 d0: the heuristic's anchor and offset.
    // A candidate is used if the rover may stand on it and the straight drive to it, blind from
    // the mast, comes no nearer to a hard edge than half the width (or than the rover stands
    // already), the rim of the blind spot it starts in aside: no shadow band crossed, no rock's
    // walls brushed on the way.
    const int blind_spot = start < 0 ? ctx.clearance.loopNear(from, o.start_snap_radius_m) : ClearanceMap::kNoLoop;
    const double needed = ctx.clearance.clearance(from, from, hw, 0, blind_spot);
    starts.accept = [&ctx, from, blind_spot, needed](int c) {
      return ctx.cost->cellTraversable(c) && ctx.clearance.clearance(from, ctx.itm.centroid[c], needed, needed, blind_spot) >= needed;
    };
    starts.anchor = Point(from.x(), from.y(), 0);
    // Candidates reach 1 m beyond the nearest traversable one (enough to leave a pocket; farther
    // starts mean a longer blind drive to them).
    const double radius = o.start_snap_radius_m, max_dz = o.start_snap_max_dz_m;
    starts.initial_cost = [&itm, from, &reach, max_dz](int c) {
      const Point& q = itm.centroid[c];
      const double d = xyDistance(q, from);
      if (d > reach || (std::isfinite(from.z()) && std::abs(q.z() - from.z()) > max_dz)) return kInf;
      return 10 * d;
    };
    nearest = ctx.locator.nearestCell(from.x(), from.y(), radius,
                                      [&](int c) { return std::isfinite(starts.initial_cost(c)) && ctx.cost->cellTraversable(c); });
    starts.offset = 9 * nearest.second;
    reach = std::min(radius, nearest.second + 1.0);
  }
  auto startError = [&] {
    return finish(start < 0 ? PlanStatus::start_outside_map : PlanStatus::start_not_traversable,
                  fmt::format("start ({:.2f}, {:.2f}) is {} and no traversable cell lies within {:.1f} m", from.x(), from.y(),
                              start < 0 ? "outside the map" : "not traversable", o.start_snap_radius_m));
  };
  if (!start_ok && nearest.first < 0) return startError();
  if (!start_ok) {
    r.start_requested = start_point;
    if (!std::isfinite(r.start_requested->z())) r.start_requested->z() = itm.centroid[nearest.first].z();
  }
  const int goal = ctx.locator.locate(to.x(), to.y(), heightHint(to));
  if (goal < 0) return finish(PlanStatus::goal_outside_map, fmt::format("goal ({:.2f}, {:.2f}) is outside the map", to.x(), to.y()));
  const Point goal_point = pointOnCell(itm, goal, to.x(), to.y());
  if (!ctx.cost->cellTraversable(goal) || !ctx.clearance.clear(itm.centroid[goal], goal_point, hw)) {
    return finish(PlanStatus::goal_not_traversable,
                  fmt::format("goal ({:.2f}, {:.2f}) lies on terrain the rover cannot stand on (slope, roughness or "
                              "less than {:.2f} m from unseen terrain)", to.x(), to.y(), hw));
  }
  r.goal = goal_point;

  const auto deadline = o.time_limit_ms > 0 ? t0 + std::chrono::microseconds(static_cast<long long>(o.time_limit_ms * 1000))
                                            : std::chrono::steady_clock::time_point::max();
  auto stop = [&] { return (cancel && cancel()) || std::chrono::steady_clock::now() > deadline; };
  const SearchResult s = searchCells(itm, *ctx.cost, starts, goal, o.algorithm, stop);
  r.stats.nodes_expanded = s.nodes_expanded;
  if (s.cancelled) return finish(PlanStatus::cancelled, "search stopped by the cancel condition or time limit");
  if (!s.found) return finish(PlanStatus::no_path, "no traversable path links the start to the goal");
  r.cells = s.cells;
  if (!start_ok) start_point = itm.centroid[r.cells.front()];
  r.start = start_point;
  const Point requested = r.start_requested ? *r.start_requested : start_point;
  r.stats.euclidean_m = std::isfinite(requested.z()) ? (goal_point - requested).norm() : xyDistance(goal_point, requested);
  r.stats.euclidean_snapped_m = (goal_point - start_point).norm();
  r.stats.cost = s.cost;
  r.edge_costs.assign(r.cells.size(), 0.0);
  for (std::size_t k = 1; k < r.cells.size(); ++k) r.edge_costs[k] = ctx.cost->edgeCost(r.cells[k - 1], r.cells[k]);
  const CorridorPath path = corridorPath(itm, ctx.clearance, r.cells, start_point, goal_point, hw, o.smoothing);
  r.waypoints = path.points;
  r.smoothing = path.used;
  r.spline = clearSpline(ctx.clearance, r.waypoints, o.spline_spacing_m, hw);
  fillStats(r, itm);
  return finish(PlanStatus::ok, "");
}

}  // namespace itmnav::planning
