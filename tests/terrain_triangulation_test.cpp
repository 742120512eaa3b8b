#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <cmath>
#include <random>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/sim/random.h"
#include "itmnav/terrain/delaunay_2d.h"
#include "itmnav/terrain/polar_triangulation.h"
#include "mesh_checks.h"
#include "test_util.h"

namespace itmnav {
namespace {

using terrain::delaunay2d;

double orient2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

bool strictlyInCircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const Eigen::Vector2d ad = a - d, bd = b - d, cd = c - d;
  const double det = ad.squaredNorm() * (bd.x() * cd.y() - bd.y() * cd.x()) -
                     bd.squaredNorm() * (ad.x() * cd.y() - ad.y() * cd.x()) +
                     cd.squaredNorm() * (ad.x() * bd.y() - ad.y() * bd.x());
  return det > 1e-9;
}

void expectDelaunay(const std::vector<Eigen::Vector2d>& pts, const terrain::Delaunay2dResult& r, std::size_t hull_vertices) {
  std::size_t distinct = 0;
  for (int d : r.duplicate_of) distinct += d < 0;
  // Euler: a triangulation of n points with h on the hull has 2n - 2 - h triangles.
  EXPECT_EQ(r.triangles.size(), 2 * distinct - 2 - hull_vertices);
  for (const auto& t : r.triangles) {
    ASSERT_GT(orient2(pts[t[0]], pts[t[1]], pts[t[2]]), 0);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (r.duplicate_of[i] >= 0 || int(i) == t[0] || int(i) == t[1] || int(i) == t[2]) continue;
      ASSERT_FALSE(strictlyInCircle(pts[t[0]], pts[t[1]], pts[t[2]], pts[i])) << "point " << i;
    }
  }
}

TEST(Delaunay2d, RandomPointsAreDelaunayOracle) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    sim::Rng rng(seed);
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 300; ++i) pts.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1));
    // Corners make the hull known: 4 vertices.
    for (const auto& c : {Eigen::Vector2d(-2, -2), Eigen::Vector2d(2, -2), Eigen::Vector2d(2, 2), Eigen::Vector2d(-2, 2)}) pts.push_back(c);
    expectDelaunay(pts, delaunay2d(pts, 1e-8), 4);
  }
}

TEST(Delaunay2d, RegularGridWithDuplicatesAndCollinearHull) {
  std::vector<Eigen::Vector2d> pts;
  const int n = 25;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) pts.emplace_back(0.01 * i, 0.02 * j);
  pts.push_back(pts[37]);  // an exact duplicate
  pts.emplace_back(0.01 * 3 + 1e-12, 0.02 * 4);  // a duplicate after snapping
  const auto r = delaunay2d(pts, 1e-9);
  EXPECT_EQ(r.duplicate_of[pts.size() - 2], 37);
  EXPECT_GE(r.duplicate_of.back(), 0);
  expectDelaunay(pts, r, 4 * (n - 1));
}

/// The triangles as sets of corners, sorted: what two triangulations of one point set share
/// whatever order they list them in.
std::vector<std::array<int, 3>> triangleSet(const std::vector<Triangle>& triangles, const std::vector<int>& renumber = {}) {
  std::vector<std::array<int, 3>> out;
  for (const auto& t : triangles) {
    std::array<int, 3> c = {t[0], t[1], t[2]};
    if (!renumber.empty())
      for (int& v : c) v = renumber[v];
    std::sort(c.begin(), c.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Delaunay2d, CoCircularTiesGiveOneTriangulationWhateverTheOrderOfThePoints) {
  // A grid (every cell's four corners co-circular) with duplicates and a jittered patch. The
  // insertion order follows the points' numbers (their rounds) and places; with the tie ranks
  // carried along, a shuffled copy must give the same triangles: the tie-breaking is one
  // consistent perturbation, whose triangulation is unique.
  std::vector<Eigen::Vector2d> pts;
  sim::Rng rng(7);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 60; ++i) pts.emplace_back(i, j);
  for (int k = 0; k < 300; ++k) pts.emplace_back(70 + rng.uniform(0, 20), rng.uniform(0, 39));
  for (int k = 0; k < 50; ++k) pts.push_back(pts[static_cast<std::size_t>(rng.uniform(0, 2399))]);  // duplicates
  const auto first = delaunay2d(pts, 1e-3);
  std::vector<int> order(pts.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 shuffle_rng(11);
  std::shuffle(order.begin(), order.end(), shuffle_rng);
  std::size_t duplicates = 0;
  for (int d : first.duplicate_of) duplicates += d >= 0;
  EXPECT_EQ(duplicates, 50u);
  // The shuffled copy keeps another point of each duplicate group (its lowest number there),
  // so points are compared by place: each by the first point at its place, whose rank every
  // copy at that place carries.
  std::vector<int> by_place(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) by_place[i] = first.duplicate_of[i] >= 0 ? first.duplicate_of[i] : static_cast<int>(i);
  std::vector<Eigen::Vector2d> shuffled;
  std::vector<int> rank;
  for (int i : order) shuffled.push_back(pts[i]), rank.push_back(by_place[i]);
  const auto second = delaunay2d(shuffled, 1e-3, rank);
  std::vector<int> back(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) back[k] = by_place[order[k]];
  EXPECT_EQ(triangleSet(first.triangles, by_place), triangleSet(second.triangles, back));
  // And it is a Delaunay triangulation of the convex hull (its boundary: the edges only one
  // triangle has).
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : first.triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  std::size_t hull = 0;
  for (const auto& [edge, count] : edges) hull += count == 1;
  expectDelaunay(pts, first, hull);
}

TEST(Delaunay2d, DegenerateInputs) {
  EXPECT_TRUE(delaunay2d({}, 1e-6).triangles.empty());
  EXPECT_TRUE(delaunay2d({{0, 0}, {1, 1}}, 1e-6).triangles.empty());
  EXPECT_TRUE(delaunay2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, 1e-6).triangles.empty());
  EXPECT_EQ(delaunay2d({{0, 0}, {1, 0}, {0, 1}}, 1e-6).triangles.size(), 1u);
}

/// A synthetic organized 360 degree scan of a plane 1 m below the sensor.
PolarScan planeScan(int rows, int cols, double el_top_deg, double el_step_deg, double hole_fraction, std::uint64_t seed) {
  PolarScan s;
  s.rows = rows;
  s.cols = cols;
  sim::Rng rng(seed);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (rng.uniform() < hole_fraction) continue;
      const double el = (el_top_deg - r * el_step_deg) * M_PI / 180;
      const double az = 2 * M_PI * c / cols;
      s.samples.push_back({az, el, 1.0 / std::sin(-el), 0.f, r, c});
    }
  }
  return s;
}

TEST(PolarTriangulation, ReturnsRuleChoosesAmongEchoesOfOneDirection) {
  // An unorganized multi-echo scan: in every direction a weak near echo (grass, 4 m) and a
  // strong far one (the ground, 6 m); in every third direction a third, middle echo that is
  // the strongest of all.
  PolarScan scan;
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 30; ++c) {
      const double az = c * 0.01, el = -0.3 + r * 0.01;
      const bool third = (r * 30 + c) % 3 == 0;
      scan.samples.push_back({az, el, 6.0, 50.f, -1, -1});
      scan.samples.push_back({az, el, 4.0, 10.f, -1, -1});
      if (third) scan.samples.push_back({az, el, 5.0, 90.f, -1, -1});
    }
  auto ranges = [&](const std::string& rule) {
    terrain::TriangulationOptions o;
    o.returns = rule;
    o.method = "delaunay";
    terrain::TriangulationStats st;
    const terrain::PolarMesh m = terrain::triangulatePolar(scan, o, &st);
    EXPECT_EQ(st.returns, rule);
    EXPECT_EQ(st.duplicates_merged, scan.samples.size() - 360);
    EXPECT_EQ(m.vertexCount(), 360u);
    return m.range;
  };
  for (double r : ranges("all-nearest")) EXPECT_EQ(r, 4.0);
  for (double r : ranges("first")) EXPECT_EQ(r, 4.0);
  for (double r : ranges("last")) EXPECT_EQ(r, 6.0);
  int fives = 0;
  for (double r : ranges("strongest")) {
    EXPECT_TRUE(r == 5.0 || r == 6.0) << r;
    fives += r == 5.0;
  }
  EXPECT_EQ(fives, 120);
  terrain::TriangulationOptions bad;
  bad.returns = "second";
  EXPECT_THROW(terrain::triangulatePolar(scan, bad), InvalidArgument);
}

TEST(PolarTriangulation, TheGeneralPathTellsAFullTurnFromOneWithAGap) {
  // 4 degree steps; a gap in azimuth up to 15 degrees is bridged (a full turn), a wider one is not.
  auto fullTurn = [](double gap_from_deg, double gap_to_deg) {
    PolarScan scan = planeScan(6, 90, -10, 3, 0.0, 1);
    auto& v = scan.samples;
    v.erase(std::remove_if(v.begin(), v.end(),
                           [&](const PolarSample& s) {
                             const double az = s.azimuth * 180 / M_PI;
                             return az >= gap_from_deg && az < gap_to_deg;
                           }),
            v.end());
    scan.rows = scan.cols = 0;  // unorganized: the general path
    terrain::TriangulationOptions o;
    o.method = "delaunay";
    terrain::TriangulationStats st;
    terrain::triangulatePolar(scan, o, &st);
    EXPECT_EQ(st.method, "delaunay");
    return st.full_turn;
  };
  EXPECT_TRUE(fullTurn(0, 0));        // no gap
  EXPECT_TRUE(fullTurn(100, 108));    // 12 degrees from 96 to 108
  EXPECT_FALSE(fullTurn(100, 120));   // 24 degrees from 96 to 120
  EXPECT_FALSE(fullTurn(300, 360));   // the gap across the turn's seam
  EXPECT_TRUE(fullTurn(350, 360));    // 12 degrees across the seam, from 348
}

TEST(PolarTriangulation, GridAndDelaunayAgreeAndNeverOverlap) {
  for (double holes : {0.0, 0.15}) {
    SCOPED_TRACE("holes " + std::to_string(holes));
    const PolarScan scan = planeScan(12, 90, -10, 3, holes, 9);
    terrain::TriangulationStats gs, ds;
    terrain::TriangulationOptions go, dopt;
    go.method = "grid";
    dopt.method = "delaunay";
    const auto grid = terrain::triangulatePolar(scan, go, &gs);
    const auto del = terrain::triangulatePolar(scan, dopt, &ds);
    EXPECT_EQ(gs.method, "grid");
    EXPECT_EQ(ds.method, "delaunay");
    EXPECT_TRUE(gs.full_turn);
    EXPECT_TRUE(ds.full_turn);
    for (const auto* m : {&grid, &del}) {
      EXPECT_EQ(test::countParamOverlapsBrute(*m), 0u);
      EXPECT_EQ(test::checkEmbedding(*m).total(), 0u);
      EXPECT_EQ(test::countNonManifoldEdges(m->mesh), 0u);
    }
    if (holes == 0.0) {
      // Complete grid: both are the full lattice, closed across the seam.
      EXPECT_EQ(grid.triangleCount(), 2u * 11 * 90);
      EXPECT_EQ(del.triangleCount(), 2u * 11 * 90);
      EXPECT_EQ(test::countBoundaryEdges(grid.mesh), 2u * 90);  // top and bottom rows only
      EXPECT_EQ(test::countBoundaryEdges(del.mesh), 2u * 90);
    }
  }
}

TEST(PolarTriangulation, SeamIsClosedOnA360Scan) {
  const PolarScan scan = planeScan(8, 120, -20, 4, 0.0, 1);
  for (const char* method : {"grid", "delaunay"}) {
    terrain::TriangulationOptions o;
    o.method = method;
    const auto m = terrain::triangulatePolar(scan, o);
    // Every vertex of an inner row has triangles on both sides of the 0/360 seam.
    std::size_t across = 0;
    for (const auto& t : m.mesh.triangles) {
      double lo = 10, hi = -10;
      for (int k = 0; k < 3; ++k) lo = std::min(lo, m.azimuth[t[k]]), hi = std::max(hi, m.azimuth[t[k]]);
      across += hi - lo > M_PI;
    }
    EXPECT_EQ(across, 2u * 7) << method;
    EXPECT_EQ(test::countBoundaryEdges(m.mesh), 2u * 120) << method;
  }
}

TEST(PolarTriangulation, DuplicateDirectionsKeepTheNearest) {
  PolarScan scan = planeScan(5, 40, -20, 5, 0.0, 2);
  PolarSample echo = scan.samples[50];
  echo.range *= 0.5;  // a nearer echo (vegetation) in the same direction
  scan.samples.push_back(echo);
  scan.samples.push_back(scan.samples[10]);
  terrain::TriangulationStats st;
  const auto m = terrain::triangulatePolar(scan, {}, &st);
  EXPECT_EQ(st.duplicates_merged, 2u);
  EXPECT_EQ(m.vertexCount(), 200u);
  bool found = false;
  for (std::size_t i = 0; i < m.vertexCount(); ++i) found |= std::abs(m.range[i] - echo.range) < 1e-12;
  EXPECT_TRUE(found);
  EXPECT_EQ(test::countParamOverlapsBrute(m), 0u);
}

TEST(PolarTriangulation, UnorganizedScanUsesDelaunay) {
  PolarScan scan = planeScan(10, 60, -15, 3, 0.1, 3);
  sim::Rng rng(4);
  for (auto& s : scan.samples) {
    s.row = s.col = -1;
    s.azimuth = wrapTwoPi(s.azimuth + rng.uniform(-0.01, 0.01));
  }
  scan.rows = scan.cols = 0;
  terrain::TriangulationStats st;
  const auto m = terrain::triangulatePolar(scan, {}, &st);
  EXPECT_EQ(st.method, "delaunay");
  EXPECT_EQ(test::countParamOverlapsBrute(m), 0u);
  EXPECT_EQ(test::checkEmbedding(m).total(), 0u);
}

/// The scan as a point list: rows and columns dropped, returns shuffled.
PolarScan asPointList(PolarScan scan, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::shuffle(scan.samples.begin(), scan.samples.end(), rng);
  for (auto& s : scan.samples) s.row = s.col = -1;
  scan.rows = scan.cols = 0;
  return scan;
}

TEST(PolarTriangulation, RecoversTheGridOfAPointListTakenOnFixedSteps) {
  const PolarScan organized = test::boxScan(0.0, 0.5);
  terrain::TriangulationStats so, su;
  const auto a = terrain::triangulatePolar(organized, {}, &so);
  const auto b = terrain::triangulatePolar(asPointList(organized, 7), {}, &su);
  ASSERT_EQ(so.method, "grid") << so.grid_rejected;
  EXPECT_EQ(su.method, "grid") << su.grid_rejected;
  EXPECT_NE(su.grid_recovered.find("columns of 0.5 deg"), std::string::npos) << su.grid_recovered;
  EXPECT_EQ(b.vertexCount(), a.vertexCount());
  EXPECT_NEAR(double(b.triangleCount()), double(a.triangleCount()), 0.002 * double(a.triangleCount()));
  const auto defects = test::checkEmbedding(b);
  EXPECT_EQ(defects.total(), 0u) << defects.misoriented << " " << defects.bad_edges << " " << defects.bad_vertex_turns;
}

TEST(PolarTriangulation, ARecoveredGridKeepsAMissingRowOpen) {
  // A lattice of 0.5 deg with every return of one elevation row gone: nothing may join the rows on
  // either side of it (the organized grid would keep that row empty, not close it).
  PolarScan scan = test::boxScan(0.0, 0.5);
  double el_mid = 0;
  {
    std::vector<double> els;
    for (const auto& s : scan.samples) els.push_back(s.elevation);
    std::sort(els.begin(), els.end());
    el_mid = els[els.size() / 2];
  }
  const double step = 0.5 * kDegree;
  std::vector<PolarSample> kept;
  for (const auto& s : scan.samples)
    if (std::abs(s.elevation - el_mid) > 0.25 * step) kept.push_back(s);
  ASSERT_LT(kept.size(), scan.samples.size());
  scan.samples = kept;
  terrain::TriangulationStats st;
  const auto m = terrain::triangulatePolar(asPointList(scan, 3), {}, &st);
  ASSERT_EQ(st.method, "grid") << st.grid_rejected;
  for (const auto& t : m.mesh.triangles) {
    const double lo = std::min({m.elevation[t[0]], m.elevation[t[1]], m.elevation[t[2]]});
    const double hi = std::max({m.elevation[t[0]], m.elevation[t[1]], m.elevation[t[2]]});
    EXPECT_LT(hi - lo, 1.5 * step) << "a triangle spans the missing row";
  }
}

TEST(PolarTriangulation, APointListOffAnyLatticeGoesToDelaunaySayingWhy) {
  PolarScan scan = asPointList(test::boxScan(0.0, 0.5), 5);
  sim::Rng rng(11);
  for (auto& s : scan.samples) s.elevation += rng.uniform(-1.0, 1.0) * kDegree;  // two steps of jitter: no rows left
  terrain::TriangulationStats st;
  const auto m = terrain::triangulatePolar(scan, {}, &st);
  EXPECT_EQ(st.method, "delaunay");
  EXPECT_TRUE(st.grid_recovered.empty());
  EXPECT_NE(st.grid_rejected.find("could not be recovered"), std::string::npos) << st.grid_rejected;
  EXPECT_EQ(test::checkEmbedding(m).total(), 0u);
}

class PolarTriangulationOnRealPointList : public ::testing::TestWithParam<const char*> {};

TEST_P(PolarTriangulationOnRealPointList, RecoversTheSensorsGrid) {
  const std::string path = test::sharedData(GetParam());
  if (path.empty()) GTEST_SKIP() << "../shared/data/" << GetParam() << " is absent";
  const PolarScan scan = io::readScan(path);
  terrain::TriangulationStats so, su;
  const auto a = terrain::triangulatePolar(scan, {}, &so);
  const auto b = terrain::triangulatePolar(asPointList(scan, 1), {}, &su);
  EXPECT_EQ(su.method, "grid") << su.grid_rejected;
  EXPECT_NE(su.grid_recovered.find(std::to_string(scan.rows) + " rows x " + std::to_string(scan.cols) + " columns"), std::string::npos)
      << su.grid_recovered;
  EXPECT_TRUE(su.full_turn);
  EXPECT_NEAR(double(b.triangleCount()), double(a.triangleCount()), 0.002 * double(a.triangleCount()));
  const auto defects = test::checkEmbedding(b);
  EXPECT_EQ(defects.total(), 0u) << defects.misoriented << " " << defects.bad_edges << " " << defects.bad_vertex_turns << " " << defects.boundary_crossings;
}

INSTANTIATE_TEST_SUITE_P(SharedData, PolarTriangulationOnRealPointList,
                         ::testing::Values("ouster-sdk-range-images/OS-1-32-G_v2.1.1_1024x10.polar.csv",
                                           "ouster-sdk-range-images/OS-0-128-U1_v2.3.0_1024x10.polar.csv"));

class PolarTriangulationOnRealScan : public ::testing::TestWithParam<const char*> {};

TEST_P(PolarTriangulationOnRealScan, TriangulatesWithoutOverlaps) {
  const std::string path = test::sharedData(GetParam());
  if (path.empty()) GTEST_SKIP() << "../shared/data/" << GetParam() << " is absent";
  const PolarScan scan = io::readScan(path);
  terrain::TriangulationStats st;
  const auto m = terrain::triangulatePolar(scan, {}, &st);
  EXPECT_EQ(st.method, "grid") << st.grid_rejected;
  EXPECT_TRUE(st.full_turn);
  EXPECT_GT(m.triangleCount(), m.vertexCount());
  const auto defects = test::checkEmbedding(m);
  EXPECT_EQ(defects.total(), 0u) << defects.misoriented << " " << defects.bad_edges << " " << defects.bad_vertex_turns << " " << defects.boundary_crossings;
  terrain::TriangulationOptions o;
  o.method = "delaunay";
  const auto d = terrain::triangulatePolar(scan, o);
  const auto dd = test::checkEmbedding(d);
  EXPECT_EQ(dd.total(), 0u) << dd.misoriented << " " << dd.bad_edges << " " << dd.bad_vertex_turns << " " << dd.boundary_crossings;
}

INSTANTIATE_TEST_SUITE_P(SharedData, PolarTriangulationOnRealScan,
                         ::testing::Values("ouster-sdk-range-images/OS-1-32-G_v2.1.1_1024x10.polar.csv",
                                           "ouster-sdk-range-images/OS-0-128-U1_v2.3.0_1024x10.polar.csv",
                                           "mrpt-vlp16-single-rotation/vlp16_scan.polar.csv"));

}  // namespace
}  // namespace itmnav
