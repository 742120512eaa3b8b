// Planning (paper §5): the cost equations against hand-computed values, A* against Dijkstra,
// statuses, and the corridor's geometric promises checked by brute force.
#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/core/planar.h"
#include "itmnav/planning/footprint_grid.h"
#include "itmnav/planning/cell_locator.h"
#include "itmnav/planning/planner.h"
#include "itmnav/sim/random.h"
#include "planning_mesh.h"

namespace itmnav {
namespace {

using planning::CostKind;
constexpr double kDeg = M_PI / 180;

terrain::Itm tiltedPlane(double slope_deg, int n = 40, double cell = 0.1) {
  const double g = std::tan(slope_deg * kDeg);
  return test::heightFieldItm(n, cell, [g](double x, double) { return g * x; });
}

TEST(PlanningCost, FootprintTermsOnATiltedPlane) {
  const terrain::Itm itm = tiltedPlane(10);
  std::vector<std::vector<int>> cov(itm.mesh.vertices.size());
  for (std::size_t t = 0; t < itm.cellCount(); ++t)
    for (int k = 0; k < 3; ++k) cov[itm.mesh.triangles[t][k]].push_back(static_cast<int>(t));
  const int mid = static_cast<int>(itm.cellCount() / 2 + 20);
  const planning::FootprintTerms f = planning::computeFootprint(itm, cov, mid, 0.4);
  // Eq. 2: every cell has the plane's normal; Eq. 9: every vertex lies on the plane.
  const Vector n = Vector(-std::sin(10 * kDeg), 0, std::cos(10 * kDeg));
  EXPECT_NEAR(f.mean_normal.dot(n), 1.0, 1e-12);
  EXPECT_NEAR(f.roughness_m, 0.0, 1e-12);
  // A disk of 0.4 m on a 0.1 m grid: about pi 0.4^2 / 0.005 cells, a few more at the rim.
  EXPECT_GT(f.cells, 100);
  EXPECT_LT(f.cells, 200);
  // Eq. 3-6: straight uphill theta = 10 deg, phi = 0; downhill -10; across, theta 0, phi 10.
  planning::TrackAngles a = planning::trackAngles(f.mean_normal, Vector(1, 0, std::tan(10 * kDeg)));
  EXPECT_NEAR(a.theta / kDeg, 10, 1e-9);
  EXPECT_NEAR(a.phi / kDeg, 0, 1e-9);
  a = planning::trackAngles(f.mean_normal, Vector(-1, 0, -std::tan(10 * kDeg)));
  EXPECT_NEAR(a.theta / kDeg, -10, 1e-9);
  a = planning::trackAngles(f.mean_normal, Vector(0, 1, 0));
  EXPECT_NEAR(a.theta / kDeg, 0, 1e-9);
  EXPECT_NEAR(a.phi / kDeg, 10, 1e-9);
  // Diagonal (1, 1, tan 10): by hand, c = n x d = (-cos, cos + sin tan, -sin), so
  // tan(phi) = sin / sqrt(cos^2 + 1 / cos^2); a is d itself, so tan(theta) = tan 10 / sqrt 2.
  a = planning::trackAngles(f.mean_normal, Vector(1, 1, std::tan(10 * kDeg)));
  const double s = std::sin(10 * kDeg), c = std::cos(10 * kDeg);
  EXPECT_NEAR(a.theta, std::atan(std::tan(10 * kDeg) / std::sqrt(2.0)), 1e-9);
  EXPECT_NEAR(a.phi, std::atan(s / std::sqrt(c * c + 1 / (c * c))), 1e-9);
}

TEST(PlanningCost, PenaltiesEq7To10AndAreaTerm) {
  planning::RoverModel r;  // theta in [-20, 20], phi 15, ka 2
  EXPECT_DOUBLE_EQ(planning::alphaPenalty(0, r), 1.0);
  EXPECT_DOUBLE_EQ(planning::alphaPenalty(10 * kDeg, r), 2.0);   // 1 + 2 * 10/20
  EXPECT_DOUBLE_EQ(planning::alphaPenalty(-10 * kDeg, r), 2.0);
  EXPECT_DOUBLE_EQ(planning::alphaPenalty(20 * kDeg, r), 3.0);
  EXPECT_TRUE(std::isinf(planning::alphaPenalty(21 * kDeg, r)));
  EXPECT_TRUE(std::isinf(planning::alphaPenalty(-21 * kDeg, r)));
  EXPECT_DOUBLE_EQ(planning::betaPenalty(15 * kDeg, r), 1.0);
  EXPECT_TRUE(std::isinf(planning::betaPenalty(16 * kDeg, r)));
  EXPECT_DOUBLE_EQ(planning::gammaPenalty(r.delta_max_m, r), 1.0);
  EXPECT_TRUE(std::isinf(planning::gammaPenalty(r.delta_max_m + 0.001, r)));
  EXPECT_DOUBLE_EQ(planning::areaTerm(0.5, 0.25, 0.25, planning::AreaTerm::paper), std::exp(1.0));
  EXPECT_DOUBLE_EQ(planning::areaTerm(0.5, 0.25, 0.25, planning::AreaTerm::shape), std::exp(0.5));
  EXPECT_DOUBLE_EQ(planning::areaTerm(0.5, 0.25, 0.25, planning::AreaTerm::none), 1.0);
}

TEST(PlanningCost, EdgeCostEq1OnATiltedPlaneAndUphillLimit) {
  planning::RoverModel rover;
  for (double slope : {5.0, 15.0, 25.0}) {
    const terrain::Itm itm = tiltedPlane(slope);
    auto cost = planning::makeCostModel(CostKind::footprint, itm, rover, planning::AreaTerm::none);
    // Two cells of one quad (same centroid row) and a move between quads straight uphill.
    const int i = 2 * (20 * 40 + 20), j = 2 * (20 * 40 + 21);  // quads (20, 20) and (21, 20), lower triangles
    const Vector d = itm.centroid[j] - itm.centroid[i];
    if (slope <= 20) EXPECT_NEAR(cost->edgeCost(i, j), d.norm() * (1 + 2 * slope / 20), 1e-7) << slope;
    else EXPECT_TRUE(std::isinf(cost->edgeCost(i, j))) << slope;
    EXPECT_EQ(cost->cellTraversable(j), slope <= 20) << slope;
  }
}

TEST(PlanningCost, RoughnessOfAStep) {
  // A 0.15 m step at x = 2 (a 0.1 m ramp): a footprint centred on it sees vertices 0.075 m
  // above and below its mean plane; one 0.5 m away sees flat ground.
  const terrain::Itm itm = test::heightFieldItm(40, 0.1, [](double x, double) { return x >= 2.05 ? 0.15 : 0.0; });
  std::vector<std::vector<int>> cov(itm.mesh.vertices.size());
  for (std::size_t t = 0; t < itm.cellCount(); ++t)
    for (int k = 0; k < 3; ++k) cov[itm.mesh.triangles[t][k]].push_back(static_cast<int>(t));
  planning::CellLocator loc(itm);
  const int on_step = loc.locate(2.04, 2.03), away = loc.locate(1.3, 2.03);
  const planning::FootprintTerms f = planning::computeFootprint(itm, cov, on_step, 0.4);
  EXPECT_GT(f.roughness_m, 0.06);
  EXPECT_LT(f.roughness_m, 0.15);
  planning::RoverModel r;
  r.delta_max_m = 0.05;
  EXPECT_TRUE(std::isinf(planning::gammaPenalty(f.roughness_m, r)));
  EXPECT_NEAR(planning::computeFootprint(itm, cov, away, 0.4).roughness_m, 0.0, 1e-12);
}

using test::randomTerrain;

TEST(PlanningSearch, AStarAndDijkstraReturnTheSameCost) {
  const std::uint64_t seed = 20261212;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  int compared = 0, with_path = 0;
  for (int m = 0; m < 6; ++m) {
    const terrain::Itm itm = randomTerrain(sim::hashCombine(seed, m));
    sim::Rng rng(sim::hashCombine(seed, 100 + m));
    for (CostKind kind : {CostKind::distance, CostKind::slope, CostKind::footprint}) {
      auto astar = planning::makeCostModel(kind, itm, {});
      auto dijkstra = planning::makeCostModel(kind, itm, {});
      for (int q = 0; q < 8; ++q) {
        const int s = rng.uniformInt(0, static_cast<int>(itm.cellCount()) - 1);
        const int g = rng.uniformInt(0, static_cast<int>(itm.cellCount()) - 1);
        const auto a = planning::searchCells(itm, *astar, s, g, planning::SearchAlgorithm::astar);
        const auto d = planning::searchCells(itm, *dijkstra, s, g, planning::SearchAlgorithm::dijkstra);
        ASSERT_EQ(a.found, d.found) << "mesh " << m << " query " << q;
        ++compared;
        if (!a.found) continue;
        ++with_path;
        EXPECT_NEAR(a.cost, d.cost, 1e-9 * d.cost) << "mesh " << m << " query " << q;
        EXPECT_LE(a.nodes_expanded, d.nodes_expanded);
        // The path is connected through shared edges and every step has a finite cost.
        for (std::size_t k = 1; k < a.cells.size(); ++k) {
          const auto& nb = itm.neighbours[a.cells[k - 1]];
          EXPECT_TRUE(nb[0] == a.cells[k] || nb[1] == a.cells[k] || nb[2] == a.cells[k]);
          EXPECT_TRUE(std::isfinite(astar->edgeCost(a.cells[k - 1], a.cells[k])));
        }
      }
    }
  }
  EXPECT_EQ(compared, 6 * 3 * 8);
  EXPECT_GT(with_path, compared / 3);  // the oracle compared real paths, not only failures
}

TEST(PlanningSearch, SeveralStartsCheckedLazilyMatchTheBestSingleStart) {
  // The planner's blind-spot start: every cell within a radius is a start at 10x its distance,
  // checked for traversability when reached. Oracle: the best of the single-start searches.
  const std::uint64_t seed = 4242;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  int with_path = 0;
  for (int m = 0; m < 4; ++m) {
    const terrain::Itm itm = randomTerrain(sim::hashCombine(seed, m));
    const planning::CellLocator locator(itm);
    sim::Rng rng(sim::hashCombine(seed, 50 + m));
    for (int q = 0; q < 12; ++q) {
      auto cost = planning::makeCostModel(CostKind::footprint, itm, {});
      const Point from(rng.uniform(0.5, 5.5), rng.uniform(0.5, 5.5), 0);
      int goal = rng.uniformInt(0, static_cast<int>(itm.cellCount()) - 1);
      for (int tries = 0; tries < 50 && !cost->cellTraversable(goal); ++tries) goal = rng.uniformInt(0, static_cast<int>(itm.cellCount()) - 1);
      planning::SearchStarts starts;
      starts.accept = [&](int c) { return cost->cellTraversable(c); };
      starts.anchor = from;
      auto initial = [&](int c) {
        const double d = std::hypot(itm.centroid[c].x() - from.x(), itm.centroid[c].y() - from.y());
        return d <= 0.8 ? 10 * d : std::numeric_limits<double>::infinity();
      };
      const auto nearest = locator.nearestCell(from.x(), from.y(), 0.8, [&](int c) { return std::isfinite(initial(c)); });
      ASSERT_GE(nearest.first, 0);
      starts.initial_cost = initial;
      starts.offset = 9 * nearest.second;
      double oracle = std::numeric_limits<double>::infinity();
      for (int c : locator.cellsNear(from.x(), from.y(), 0.8)) {
        if (!cost->cellTraversable(c)) continue;
        const auto one = planning::searchCells(itm, *cost, c, goal, planning::SearchAlgorithm::dijkstra);
        if (one.found) oracle = std::min(oracle, one.cost + initial(c));
      }
      for (auto algorithm : {planning::SearchAlgorithm::astar, planning::SearchAlgorithm::dijkstra}) {
        const auto r = planning::searchCells(itm, *cost, starts, goal, algorithm);
        ASSERT_EQ(r.found, std::isfinite(oracle)) << "mesh " << m << " query " << q;
        if (!r.found) continue;
        EXPECT_NEAR(r.cost, oracle, 1e-9 * oracle) << "mesh " << m << " query " << q;
        EXPECT_TRUE(cost->cellTraversable(r.cells.front()));
        EXPECT_EQ(r.cells.back(), goal);
        with_path += algorithm == planning::SearchAlgorithm::astar;
      }
    }
  }
  std::printf("%d of 48 queries found a path\n", with_path);
  EXPECT_GE(with_path, 12);  // the oracle compared real paths, not only failures
}

TEST(PlanningLocator, NearestCellIsTheBruteForceNearest) {
  const terrain::Itm itm = randomTerrain(99);
  const planning::CellLocator locator(itm);
  sim::Rng rng(5);
  for (int q = 0; q < 200; ++q) {
    const double x = rng.uniform(-1, 7), y = rng.uniform(-1, 7), radius = rng.uniform(0.05, 2);
    auto accept = [&](int c) { return c % 3 != 0; };
    const auto [best, best_d] = test::nearestCellBruteForce(itm, x, y, radius, accept);
    const auto found = locator.nearestCell(x, y, radius, accept);
    ASSERT_EQ(found.first >= 0, best >= 0) << "query " << q;
    if (best >= 0) {
      EXPECT_DOUBLE_EQ(found.second, best_d) << "query " << q;
    }
  }
}

TEST(PlanningClearance, QueriesMatchTheBruteForceDistanceToHardEdges) {
  // Hard edges of a holed terrain, listed independently: every boundary edge of a hole wider
  // than min_hole_m (all the holes here are), and no wall cells (the terrain is gentle).
  const terrain::Itm itm = randomTerrain(31);
  planning::RoverModel rover;
  rover.hard_cell_slope_deg = 89;
  const planning::ClearanceMap map(itm, rover);
  std::vector<std::array<Point, 2>> edges;
  for (std::size_t t = 0; t < itm.cellCount(); ++t)
    for (int k = 0; k < 3; ++k)
      if (itm.neighbours[t][k] < 0) edges.push_back({itm.mesh.vertices[itm.mesh.triangles[t][k]], itm.mesh.vertices[itm.mesh.triangles[t][(k + 1) % 3]]});
  ASSERT_EQ(map.hardEdgeCount(), edges.size());
  auto brute = [&](const Point& a, const Point& b, double limit) {
    double best = limit;
    for (const auto& e : edges) {
      // Dense sampling of ab against the exact point-segment distance: an upper bound within 1 mm.
      for (int s = 0; s <= 200; ++s) best = std::min(best, pointSegmentXy(a + (b - a) * (s / 200.0), e[0], e[1]));
    }
    return best;
  };
  sim::Rng rng(12);
  for (int q = 0; q < 150; ++q) {
    const Point a(rng.uniform(-0.5, 6.5), rng.uniform(-0.5, 6.5), 0);
    const Point b = q % 2 ? a : Point(a.x() + rng.uniform(-0.6, 0.6), a.y() + rng.uniform(-0.6, 0.6), 0);
    const double limit = rng.uniform(0.1, 0.8);
    const double got = map.clearance(a, b, limit), want = brute(a, b, limit);
    EXPECT_LE(got, want + 1e-9) << "query " << q;
    EXPECT_GE(got, want - 2e-3) << "query " << q;
    // With stop_below the answer may stop early below it, and is the same above it.
    const double early = map.clearance(a, b, limit, 0.5 * limit);
    if (want < 0.5 * limit - 2e-3) {
      EXPECT_LT(early, 0.5 * limit) << "query " << q;
    }
    if (got >= 0.5 * limit) {
      EXPECT_EQ(early, got) << "query " << q;
    }
  }
}

TEST(PlanningPlan, CorridorSegmentsAreInsideWithClearance) {
  const std::uint64_t seed = 77;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  int checked = 0, spline_checked = 0;
  for (int m = 0; m < 5; ++m) {
    const terrain::Itm itm = randomTerrain(sim::hashCombine(seed, m));
    sim::Rng rng(sim::hashCombine(seed, 50 + m));
    for (planning::Smoothing sm : {planning::Smoothing::greedy, planning::Smoothing::funnel}) {
      planning::PlannerOptions o;
      o.smoothing = sm;
      o.cost = CostKind::distance;
      planning::PlanningContext ctx(itm, o);
      for (int q = 0; q < 10; ++q) {
        const Point from(rng.uniform(0.3, 5.7), rng.uniform(0.3, 5.7), NAN), to(rng.uniform(0.3, 5.7), rng.uniform(0.3, 5.7), NAN);
        const planning::PlanResult r = planning::plan(ctx, from, to);
        if (r.status != planning::PlanStatus::ok) continue;
        ASSERT_GE(r.waypoints.size(), 2u);
        for (int c : r.cells) EXPECT_TRUE(ctx.cost->cellTraversable(c));
        for (std::size_t k = 1; k < r.waypoints.size(); ++k) {
          const Point &a = r.waypoints[k - 1], &b = r.waypoints[k];
          EXPECT_TRUE(test::segmentCoveredBruteForce(itm, a, b, r.cells)) << "mesh " << m << " query " << q << " segment " << k;
          EXPECT_GE(test::boundaryClearanceBruteForce(itm, a, b), o.rover.halfWidth() - 1e-9) << "mesh " << m << " query " << q;
          ++checked;
        }
        EXPECT_NEAR((r.waypoints.back() - r.goal).norm(), 0, 1e-9);
        // The spline the rover drives, not only the polyline, keeps the clearance.
        ASSERT_GE(r.spline.size(), 2u);
        EXPECT_NEAR((r.spline.front() - r.waypoints.front()).norm(), 0, 1e-9);
        EXPECT_NEAR((r.spline.back() - r.waypoints.back()).norm(), 0, 1e-6);
        for (std::size_t k = 1; k < r.spline.size(); ++k) {
          EXPECT_GE(test::boundaryClearanceBruteForce(itm, r.spline[k - 1], r.spline[k]), o.rover.halfWidth() - 1e-9)
              << "mesh " << m << " query " << q << " spline piece " << k;
          ++spline_checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 40);
  EXPECT_GT(spline_checked, 200);
}

TEST(PlanningPlan, FunnelIsNoLongerThanGreedyNorGreedyThanRaw) {
  const terrain::Itm itm = tiltedPlane(3, 60, 0.1);
  double len[3];
  int k = 0;
  for (planning::Smoothing sm : {planning::Smoothing::none, planning::Smoothing::greedy, planning::Smoothing::funnel}) {
    planning::PlannerOptions o;
    o.smoothing = sm;
    const planning::PlanResult r = planning::plan(itm, Point(0.6, 0.7, NAN), Point(5.2, 4.1, NAN), o);
    ASSERT_EQ(r.status, planning::PlanStatus::ok);
    len[k++] = r.stats.length_m;
  }
  EXPECT_LT(len[1], len[0]);
  EXPECT_LE(len[2], len[1] + 1e-9);
  EXPECT_NEAR(len[2], std::hypot(4.6, 3.4) / std::cos(3 * kDeg), 0.2);  // nearly straight
}

TEST(PlanningPlan, StatusesForUnreachableOutsideAndUntraversable) {
  // Two plateaus split by a 1 m gap with no data: no path across.
  const terrain::Itm itm = test::heightFieldItm(60, 0.1, [](double x, double) { return x > 4.0 ? 0.5 * (x - 4.0) : 0.0; },
                                               [](double x, double) { return x > 2 && x < 3; });
  EXPECT_EQ(planning::plan(itm, Point(1, 2.5, NAN), Point(4.9, 2.5, NAN)).status, planning::PlanStatus::goal_not_traversable);  // 26.6 deg
  EXPECT_EQ(planning::plan(itm, Point(1, 2.5, NAN), Point(3.4, 2.5, NAN)).status, planning::PlanStatus::no_path);
  EXPECT_EQ(planning::plan(itm, Point(1, 2.5, NAN), Point(9, 9, NAN)).status, planning::PlanStatus::goal_outside_map);
  EXPECT_EQ(planning::plan(itm, Point(-5, 2.5, NAN), Point(1, 1, NAN)).status, planning::PlanStatus::start_outside_map);
  planning::PlannerOptions no_snap;
  no_snap.start_snap_radius_m = 0.5;  // the flat strip at x < 4 is 1.4 m away
  EXPECT_EQ(planning::plan(itm, Point(5.4, 2.5, NAN), Point(1, 1, NAN), no_snap).status, planning::PlanStatus::start_not_traversable);
  // A start in a hole moves to the nearest good cell within the snap radius, and says so.
  const terrain::Itm holed = test::heightFieldItm(50, 0.1, [](double, double) { return 0.0; },
                                                  [](double x, double y) { return std::hypot(x - 2.5, y - 2.5) < 0.6; });
  const planning::PlanResult r = planning::plan(holed, Point(2.5, 2.5, NAN), Point(4.5, 2.5, NAN));
  ASSERT_EQ(r.status, planning::PlanStatus::ok) << r.message;
  ASSERT_TRUE(r.start_requested.has_value());
  EXPECT_GT(std::hypot(r.start.x() - 2.5, r.start.y() - 2.5), 0.6 + 0.25 - 0.1);
  EXPECT_LT(std::hypot(r.start.x() - 2.5, r.start.y() - 2.5), 1.2);
  planning::PlannerOptions tight;
  tight.start_snap_radius_m = 0.3;
  EXPECT_EQ(planning::plan(holed, Point(2.5, 2.5, NAN), Point(4.5, 2.5, NAN), tight).status, planning::PlanStatus::start_outside_map);
  // The cancel condition stops the search.
  EXPECT_EQ(planning::plan(holed, Point(0.5, 0.5, NAN), Point(4.5, 4.5, NAN), {}, [] { return true; }).status,
            planning::PlanStatus::cancelled);
}

TEST(PlanningPlan, WeightedSlopeIsEq11) {
  const terrain::Itm itm = tiltedPlane(8);
  const planning::PlanResult r = planning::plan(itm, Point(0.5, 0.5, NAN), Point(3.5, 3.0, NAN));
  ASSERT_EQ(r.status, planning::PlanStatus::ok);
  EXPECT_NEAR(r.stats.weighted_slope_deg, 8, 1e-6);
  EXPECT_NEAR(r.stats.max_slope_deg, 8, 1e-6);
  // Where the area weighting differs from a plain mean: 4 degrees for x < 2 m, 40 beyond, on
  // a grid of equal xy cells, so a steep cell has 1.3x the area of a gentle one.
  const double g1 = std::tan(4 * kDeg), g2 = std::tan(40 * kDeg);
  const terrain::Itm two = test::heightFieldItm(40, 0.1, [&](double x, double) { return x < 2 ? g1 * x : g1 * 2 + g2 * (x - 2); });
  planning::PlannerOptions o;
  o.cost = planning::CostKind::distance;  // the footprint's limits aside: this is about the statistic
  const planning::PlanResult q = planning::plan(two, Point(0.5, 2.0, NAN), Point(3.5, 2.0, NAN), o);
  ASSERT_EQ(q.status, planning::PlanStatus::ok) << q.message;
  double num = 0, den = 0, plain = 0;
  int gentle = 0, steep = 0;
  for (int c : q.cells) {
    num += two.area[c] * two.slope[c];
    den += two.area[c];
    plain += two.slope[c];
    (two.slope[c] < 10 * kDeg ? gentle : steep) += 1;
  }
  ASSERT_GT(gentle, 3);
  ASSERT_GT(steep, 3);
  plain /= double(q.cells.size());
  EXPECT_NEAR(q.stats.weighted_slope_deg, num / den / kDeg, 1e-9);
  EXPECT_GT(q.stats.weighted_slope_deg - plain / kDeg, 0.5);  // a plain mean would not pass
  EXPECT_NEAR(q.stats.max_slope_deg, 40, 1e-6);
}

TEST(PlanningSpline, CatmullRomEveryHalfMetreThroughTheEnds) {
  const std::vector<Point> pts = {{0, 0, 0}, {3, 0, 0}, {3, 4, 0.5}, {6, 6, 0.5}};
  const std::vector<Point> s = planning::catmullRom(pts, 0.5);
  EXPECT_NEAR((s.front() - pts.front()).norm(), 0, 1e-12);
  EXPECT_NEAR((s.back() - pts.back()).norm(), 0, 1e-12);
  for (std::size_t k = 1; k + 1 < s.size(); ++k) EXPECT_NEAR((s[k] - s[k - 1]).norm(), 0.5, 0.02) << k;  // chords of 0.5 m arcs
  // It passes through the interior control points (within one sample).
  for (const Point& p : {pts[1], pts[2]}) {
    double best = 1e9;
    for (const Point& q : s) best = std::min(best, (q - p).norm());
    EXPECT_LT(best, 0.26);
  }
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

/// Eq. 9 over the vertices whose xy-bin (the footprint grid's: `bin` square from the lowest x
/// and y) lies in the digital disk of radius r around x_j's bin, against the plane through
/// x_j with normal n.
double sameBinsRoughness(const terrain::Itm& itm, double bin, double r, int cell, const Vector& n) {
  double x0 = INFINITY, y0 = INFINITY;
  for (const Point& p : itm.mesh.vertices) x0 = std::min(x0, p.x()), y0 = std::min(y0, p.y());
  const Point& xj = itm.centroid[cell];
  const int i0 = static_cast<int>((xj.x() - x0) / bin), j0 = static_cast<int>((xj.y() - y0) / bin);
  double worst = 0;
  for (const Point& p : itm.mesh.vertices) {
    const int i = static_cast<int>((p.x() - x0) / bin), j = static_cast<int>((p.y() - y0) / bin);
    if (std::hypot(i - i0, j - j0) * bin > r) continue;
    worst = std::max(worst, std::abs(n.dot(p - xj)));
  }
  return worst;
}

TEST(PlanningFootprint, BinnedTermsBoundTheExactOnes) {
  // Oracle: the binned footprint's roughness is never below the exact Eq. 9 value over the
  // same vertices by more than float rounding, and at most bin * sin(tilt) + noise above;
  // the mean normals agree within a few degrees.
  const std::uint64_t seed = 4242;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  for (int m = 0; m < 4; ++m) {
    const terrain::Itm itm = randomTerrain(sim::hashCombine(seed, m));
    std::vector<std::vector<int>> cov(itm.mesh.vertices.size());
    for (std::size_t t = 0; t < itm.cellCount(); ++t)
      for (int k = 0; k < 3; ++k) cov[itm.mesh.triangles[t][k]].push_back(static_cast<int>(t));
    planning::FootprintGrid grid(itm, 0.4);
    sim::Rng rng(sim::hashCombine(seed, 9 + m));
    for (int q = 0; q < 50; ++q) {
      const int c = rng.uniformInt(0, static_cast<int>(itm.cellCount()) - 1);
      const auto exact = planning::computeFootprint(itm, cov, c, 0.4);
      const auto binned = grid.terms(c);
      EXPECT_LT(std::acos(std::clamp(exact.mean_normal.dot(binned.mean_normal), -1.0, 1.0)) / kDeg, 8.0) << m << " " << c;
      // The binned disk differs from the exact one by up to a bin at the rim, where the terrain
      // can rise by bin * slope; the bound itself adds bin * sin(tilt).
      EXPECT_GT(binned.roughness_m, exact.roughness_m - 0.03) << m << " " << c;
      EXPECT_LT(binned.roughness_m, exact.roughness_m + 0.06) << m << " " << c;
      // The header's promise, exactly: over the vertices of the disk's own bins, Eq. 9 against
      // the binned mean plane through x_j is never above the binned delta.
      EXPECT_GE(binned.roughness_m, sameBinsRoughness(itm, grid.binSize(), 0.4, c, binned.mean_normal)) << m << " " << c;
    }
  }
  // On a plane both are exact: every bin's vertices lie on it.
  const terrain::Itm flat = test::heightFieldItm(40, 0.1, [](double, double) { return 0.3; });
  planning::FootprintGrid grid(flat, 0.4);
  EXPECT_NEAR(grid.terms(800).roughness_m, 0.0, 1e-6);
  EXPECT_NEAR(grid.terms(800).mean_normal.z(), 1.0, 1e-12);
}

TEST(PlanningPlan, ExactAndBinnedFootprintsFindPathsOfSimilarCost) {
  const terrain::Itm itm = randomTerrain(99);
  planning::PlannerOptions exact, binned;
  exact.rover.exact_footprint = true;
  int both = 0;
  sim::Rng rng(5);
  for (int q = 0; q < 30; ++q) {
    const Point a(rng.uniform(0.5, 5.5), rng.uniform(0.5, 5.5), NAN), b(rng.uniform(0.5, 5.5), rng.uniform(0.5, 5.5), NAN);
    const auto e = planning::plan(itm, a, b, exact), f = planning::plan(itm, a, b, binned);
    if (e.status != planning::PlanStatus::ok || f.status != planning::PlanStatus::ok) continue;
    ++both;
    EXPECT_LT(std::abs(e.stats.length_m - f.stats.length_m), 0.25 * e.stats.length_m + 0.5);
    // Costs too: the binned terms move a path's cost by the bin at the disk's rim (measured:
    // binned / exact 0.88-1.04 on these queries).
    EXPECT_LT(std::abs(f.stats.cost - e.stats.cost), 0.15 * e.stats.cost) << q;
  }
  EXPECT_GT(both, 3);
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(PlanningSpline, StaysNearThePolylineAtSharpCorners) {
  // Control points every 0.5 m keep the curve on the corridor path: it only rounds corners.
  const std::vector<Point> pts = {{0, 0, 0}, {6, 0, 0}, {6.5, 5, 0}, {1, 5.5, 0}, {1.5, 9, 0}};
  const std::vector<Point> s = planning::catmullRom(pts, 0.5);
  double worst = 0;
  for (const Point& q : s) {
    double best = 1e9;
    for (std::size_t k = 1; k < pts.size(); ++k) {
      const Vector d = pts[k] - pts[k - 1];
      const double t = std::clamp((q - pts[k - 1]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (pts[k - 1] + t * d - q).norm());
    }
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 0.15);
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(PlanningRover, AnOutOfRangeRoverIsRefusedByThePlannerNamingTheField) {
  const terrain::Itm itm = test::heightFieldItm(20, 0.25, [](double, double) { return 0.0; });
  planning::PlannerOptions o;
  o.rover.theta_max_deg = 95;
  try {
    planning::PlanningContext context(itm, o);
    FAIL() << "accepted theta_max_deg = 95";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("theta_max_deg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("95"), std::string::npos) << e.what();
  }
  o.rover = planning::RoverModel();
  o.rover.footprint_radius_m = 0;
  EXPECT_THROW(planning::plan(itm, Point(1, 1, NAN), Point(3, 3, NAN), o), InvalidArgument);
  EXPECT_NO_THROW(planning::validateRover(planning::RoverModel()));
}

}  // namespace
}  // namespace itmnav
