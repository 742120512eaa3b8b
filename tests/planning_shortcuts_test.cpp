// The planner's shortcuts against brute force: the shell-by-shell nearest-cell walk, cell
// clearance settled from corners and neighbours, per-bin clearance bounds, and footprints
// binned relative to the lowest vertex.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "itmnav/planning/cell_locator.h"
#include "itmnav/planning/footprint_grid.h"
#include "itmnav/planning/planner.h"
#include "itmnav/sim/random.h"
#include "planning_mesh.h"

namespace itmnav {
namespace {

TEST(PlanningShortcuts, NearestCellWalksShellsAndTiesExactly) {
  // A dense regular grid: thousands of candidates per ring and many exactly tied distances
  // (queries at grid vertices and cell centres), most of the nearest ones refused.
  const terrain::Itm itm = test::heightFieldItm(120, 0.02, [](double, double) { return 0.0; });
  const planning::CellLocator locator(itm);
  sim::Rng rng(17);
  for (int q = 0; q < 120; ++q) {
    const double x = 0.02 * rng.uniformInt(10, 110) + (q % 3 == 0 ? 0.01 : 0.0), y = 0.02 * rng.uniformInt(10, 110);
    const double refuse_within = rng.uniform(0, 0.6), radius = rng.uniform(0.1, 1.5);
    auto accept = [&](int c) {
      return std::hypot(itm.centroid[c].x() - x, itm.centroid[c].y() - y) > refuse_within && c % 7 != 0;
    };
    const auto [best, best_d] = test::nearestCellBruteForce(itm, x, y, radius, accept);
    const auto found = locator.nearestCell(x, y, radius, accept);
    ASSERT_EQ(found.first >= 0, best >= 0) << "query " << q;
    if (best < 0) continue;
    EXPECT_DOUBLE_EQ(found.second, best_d) << "query " << q;
    EXPECT_TRUE(accept(found.first)) << "query " << q;
    EXPECT_DOUBLE_EQ(std::hypot(itm.centroid[found.first].x() - x, itm.centroid[found.first].y() - y), best_d) << "query " << q;
  }
}

TEST(PlanningShortcuts, CellClearanceDecisionsMatchTheBruteForceDistance) {
  // Whether a cell keeps half the rover's width from every hard edge is settled by a corner,
  // by a neighbour's bound or by a query, depending on the order cells are asked in. Every
  // order must give the brute-force answer.
  planning::PlannerOptions o;
  o.rover.hard_cell_slope_deg = 89;  // hard edges: the mesh boundary (every hole is wider than min_hole_m)
  const double hw = o.rover.halfWidth();
  for (int m = 0; m < 3; ++m) {
    const terrain::Itm itm = test::randomTerrain(sim::hashCombine(61, m));
    const auto inner = planning::makeCostModel(o.cost, itm, o.rover, o.area_term);
    std::vector<double> brute(itm.cellCount());
    for (std::size_t c = 0; c < itm.cellCount(); ++c) brute[c] = test::boundaryClearanceBruteForce(itm, itm.centroid[c], itm.centroid[c]);
    std::vector<int> order(itm.cellCount());
    std::iota(order.begin(), order.end(), 0);
    for (int pass = 0; pass < 3; ++pass) {
      if (pass == 1) std::shuffle(order.begin(), order.end(), std::mt19937(m));
      if (pass == 2)  // outwards from a hole's rim, as a snapped start asks them
        std::sort(order.begin(), order.end(), [&](int a, int b) { return brute[a] < brute[b]; });
      planning::PlanningContext ctx(itm, o);
      int mismatches = 0;
      for (int c : order) {
        if (std::abs(brute[c] - hw) < 1e-9) continue;
        const bool want = brute[c] >= hw && inner->cellTraversable(c);
        mismatches += ctx.cost->cellTraversable(c) != want;
      }
      EXPECT_EQ(mismatches, 0) << "mesh " << m << " pass " << pass;
    }
  }
}

TEST(PlanningShortcuts, BinClearanceIsALowerBoundAndTheLimitFarFromEdges) {
  planning::RoverModel rover;
  rover.hard_cell_slope_deg = 89;
  const terrain::Itm itm = test::randomTerrain(8);
  const planning::ClearanceMap map(itm, rover);
  const double limit = rover.halfWidth() + 0.1, bin = rover.halfWidth();
  sim::Rng rng(3);
  int far = 0;
  for (int q = 0; q < 400; ++q) {
    const Point p(rng.uniform(0.1, 5.9), rng.uniform(0.1, 5.9), 0);
    const double truth = test::boundaryClearanceBruteForce(itm, p, p), got = map.binClearance(p.x(), p.y(), limit);
    EXPECT_LE(got, truth + 1e-12) << "query " << q;
    // The bin's centre lies within half a diagonal of p: with the edges a diagonal beyond the
    // limit, the bound is the limit itself, exactly.
    if (truth >= limit + 2 * bin * M_SQRT1_2 + 1e-9) {
      ++far;
      EXPECT_EQ(got, limit) << "query " << q;
    }
  }
  EXPECT_GT(far, 20);
}

TEST(PlanningShortcuts, FootprintsAreTheSameAtAnyHeight) {
  // Heights are binned relative to the lowest vertex, so a DEM at -4,000 m (Mars datum) keeps
  // the footprint terms of the same terrain at 0 m.
  auto height = [](double x, double y) { return 0.15 * std::sin(1.3 * x) * std::cos(0.9 * y) + 0.02 * std::sin(17 * x + 5 * y); };
  const terrain::Itm low = test::heightFieldItm(40, 0.1, [&](double x, double y) { return height(x, y) - 4000; });
  const terrain::Itm level = test::heightFieldItm(40, 0.1, height);
  planning::FootprintGrid a(low, 0.4), b(level, 0.4);
  for (std::size_t c = 0; c < level.cellCount(); c += 37) {
    const auto fa = a.terms(static_cast<int>(c)), fb = b.terms(static_cast<int>(c));
    EXPECT_NEAR(fa.roughness_m, fb.roughness_m, 1e-4) << c;
    EXPECT_NEAR(fa.mean_normal.dot(fb.mean_normal), 1.0, 1e-9) << c;
    EXPECT_EQ(fa.cells, fb.cells) << c;
  }
}

TEST(PlanningShortcuts, ASnappedStartNeverLiesAcrossAShadow) {
  // The start sits in its blind spot; 0.3 m beyond the blind spot's rim a shadow band 0.6 m wide
  // cuts the scan from top to bottom, with the goal beyond it. Cells past the band lie within the
  // snap's reach, but the blind drive to them would cross the band: no start may be taken there.
  auto flat = [](double, double) { return 0.0; };
  auto blind = [](double x, double y) { return std::hypot(x - 5, y - 15) < 0.6; };
  const terrain::Itm open = test::heightFieldItm(120, 0.25, flat, blind);
  const terrain::Itm banded = test::heightFieldItm(120, 0.25, flat, [&](double x, double y) { return blind(x, y) || (x > 5.9 && x < 6.5); });
  const Point from(5, 15, NAN), to(10, 15, NAN);
  const auto without = planning::plan(open, from, to);
  ASSERT_EQ(without.status, planning::PlanStatus::ok) << without.message;
  EXPECT_TRUE(without.start_requested.has_value());  // snapped out of the blind spot
  const auto with = planning::plan(banded, from, to);
  EXPECT_EQ(with.status, planning::PlanStatus::no_path) << "start (" << with.start.x() << ", " << with.start.y() << ")";
  // A goal on the rover's own side is still planned to, from a start on that side.
  const auto near = planning::plan(banded, from, Point(5, 20, NAN));
  ASSERT_EQ(near.status, planning::PlanStatus::ok) << near.message;
  EXPECT_LT(near.start.x(), 5.9);
  // Every snapped start keeps the drive to it half the width from the band.
  planning::PlanningContext ctx(banded, {});
  for (double y : {12.0, 15.0, 18.0}) {
    const auto r = planning::plan(ctx, from, Point(3, y, NAN));
    ASSERT_EQ(r.status, planning::PlanStatus::ok) << r.message;
    EXPECT_LT(r.start.x(), 5.9 - 0.25 + 1e-9) << y;
  }
}

}  // namespace
}  // namespace itmnav
