#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include <tbb/global_control.h>

#include "itmnav/core/distance.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/terrain/artifact_filters.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/terrain/itm.h"
#include "itmnav/spatial/mesh_distance.h"
#include "itmnav/terrain/polar_triangulation.h"
#include "mesh_checks.h"
#include "test_util.h"

namespace itmnav {
namespace {

/// A polar mesh of the given sensor-frame triangles (each its own three vertices).
terrain::PolarMesh handMade(const std::vector<std::array<Point, 3>>& tris) {
  terrain::PolarMesh m;
  for (const auto& t : tris) {
    const int base = static_cast<int>(m.vertexCount());
    for (const auto& p : t) {
      const PolarSample s = cartesianToPolar(p);
      m.mesh.vertices.push_back(p);
      m.azimuth.push_back(s.azimuth);
      m.elevation.push_back(s.elevation);
      m.range.push_back(s.range);
      m.sample.push_back(base);
    }
    m.mesh.triangles.emplace_back(base, base + 1, base + 2);
  }
  return m;
}

TEST(ArtifactFilters, EachFilterRemovesItsArtifactAndKeepsGoodGround) {
  const double h = -0.8;  // ground 0.8 m below the sensor
  const std::vector<std::array<Point, 3>> tris = {
      {Point(4.0, 0.0, h), Point(4.3, 0.0, h), Point(4.0, 0.1, h)},        // good ground
      {Point(4.0, 0.0, -0.5), Point(6.5, 0.0, h), Point(4.0, 0.05, -0.5)},  // shadow: rock top to far ground
      {Point(8.0, 0.0, h), Point(9.5, 0.0, h), Point(8.0, 0.9, h)},        // frontier: 4 m perimeter, ratio ok
      {Point(5.0, 0.0, h), Point(5.0, 0.1, h), Point(5.3, 0.05, h + 0.3 * 0.0)}};
  // The fourth: a wall seen edge-on, its plane containing the line of sight.
  auto m = handMade(tris);
  const Point a(5.0, 0.0, h), dir = a.normalized();
  m.mesh.vertices[9] = a;
  m.mesh.vertices[10] = a + 0.2 * dir;
  m.mesh.vertices[11] = a + 0.1 * dir + Point(0, 0, 0.05);
  for (int v = 9; v < 12; ++v) m.range[v] = m.mesh.vertices[v].norm();
  terrain::FilterStats st;
  const auto kept = terrain::filterArtifacts(m, {}, &st);
  EXPECT_EQ(st.range_ratio, 1u);
  EXPECT_EQ(st.perimeter, 1u);
  EXPECT_EQ(st.incidence, 1u);
  ASSERT_EQ(kept.triangleCount(), 1u);
  EXPECT_NEAR(kept.mesh.vertices[0].x(), 4.0, 1e-12);
}

using test::boxScan;

/// Brute force: distance from p to the nearest triangle of m.
double bruteDistance(const Point& p, const TriangleMesh& m) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) best = std::min(best, pointTriangleDistance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
  return best;
}

TEST(Decimation, BoundHoldsOnEveryOriginalPointAndShadowStaysOpen) {
  const PolarScan scan = boxScan(0.005);
  const auto full = terrain::triangulatePolar(scan);
  const auto filtered = terrain::filterArtifacts(full);
  for (double target : {0.8, 0.9, 0.95}) {
    SCOPED_TRACE("target " + std::to_string(target));
    terrain::DecimationOptions o;
    o.target_ratio = target;
    terrain::DecimationStats st;
    const auto dec = terrain::decimate(filtered, o, &st);
    EXPECT_LT(dec.triangleCount(), filtered.triangleCount() / 3);
    EXPECT_EQ(test::checkEmbedding(dec).total(), 0u);
    // Exhaustive oracle: every vertex of the filtered mesh within the bound of the result.
    double worst = 0;
    for (const auto& p : filtered.mesh.vertices) worst = std::max(worst, bruteDistance(p, dec.mesh));
    EXPECT_LE(worst, o.max_error_m + 1e-9);
    EXPECT_LE(st.max_assigned_error_m, o.max_error_m);
    // And the other way: dense samples of the result (2 cm apart) near the filtered mesh.
    const spatial::BoundCheck both = spatial::measureBound(filtered.mesh, dec.mesh, 0.02);
    EXPECT_LE(both.reverse_max_m, o.max_error_m + 1e-6) << both.reverse_samples << " samples";
    // The shadow behind the box (ground from x = 4.5 to 9 m) stays a hole: nothing of either
    // mesh lies over it, while the ground beside it is still there.
    const spatial::RayCaster dec_caster(dec.mesh), filt_caster(filtered.mesh);
    for (double x : {5.5, 6.5, 7.5, 8.5}) {
      EXPECT_FALSE(filt_caster.heightAt(x, 0.0).has_value()) << x;
      EXPECT_FALSE(dec_caster.heightAt(x, 0.0).has_value()) << x;
      EXPECT_TRUE(dec_caster.heightAt(x, 3.5).has_value()) << x;
    }
  }
}

/// A 360 degree scan of flat ground with a box on it, large enough for the sector rounds (one
/// sector per 2,500 triangles: 16 or more).
terrain::PolarMesh groundWithBoxScan() {
  TriangleMesh world = test::makePlane(30, 6, 0.0);
  test::appendBox(world, Point(4.0, -0.6, -0.1), Point(4.5, 0.6, 0.4));
  const spatial::RayCaster caster(world);
  sim::LidarOptions lidar = sim::sensorPreset("sick360");
  lidar.range_noise_m = 0.005;
  lidar.azimuth_step_deg = 1.0;
  lidar.max_range_m = 12;
  return terrain::filterArtifacts(terrain::triangulatePolar(sim::simulateScan(caster, sim::sensorPoseAt(caster, 0, 0, 0, 0.8), lidar)));
}

TEST(Decimation, SectorsInParallelGiveTheSameMeshOnAnyThreadCount) {
  const auto filtered = groundWithBoxScan();
  ASSERT_GE(filtered.triangleCount(), 40000u);
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return terrain::decimate(filtered, {});
  };
  const auto one = run(1), two = run(2), four = run(4);
  ASSERT_EQ(one.triangleCount(), two.triangleCount());
  ASSERT_EQ(one.triangleCount(), four.triangleCount());
  for (std::size_t t = 0; t < one.triangleCount(); ++t) {
    ASSERT_EQ(one.mesh.triangles[t], two.mesh.triangles[t]) << t;
    ASSERT_EQ(one.mesh.triangles[t], four.mesh.triangles[t]) << t;
  }
  EXPECT_LT(two.triangleCount(), filtered.triangleCount() / 3);
  EXPECT_EQ(test::checkEmbedding(two).total(), 0u);
  const spatial::BoundCheck both = spatial::measureBound(filtered.mesh, two.mesh, 0.02);
  EXPECT_LE(both.forward_max_m, 0.015 + 1e-6);
  EXPECT_LE(both.reverse_max_m, 0.015 + 1e-6) << both.reverse_samples << " samples";
}

TEST(Decimation, ResultIsMadeOfTheInputsVerticesWhateverTheirOrder) {
  // The decimation works on a copy in azimuth order; its result must come back as the input's
  // vertices, from any input order, and still hold the bound.
  const auto rows = groundWithBoxScan();
  terrain::PolarMesh shuffled = rows;
  std::vector<int> to_rows(rows.vertexCount()), to_shuffled(rows.vertexCount());
  for (std::size_t i = 0; i < to_rows.size(); ++i) to_rows[i] = static_cast<int>(i);
  std::mt19937 rng(7);
  std::shuffle(to_rows.begin(), to_rows.end(), rng);
  for (std::size_t i = 0; i < to_rows.size(); ++i) {
    const int v = to_rows[i];
    to_shuffled[v] = static_cast<int>(i);
    shuffled.mesh.vertices[i] = rows.mesh.vertices[v];
    shuffled.azimuth[i] = rows.azimuth[v];
    shuffled.elevation[i] = rows.elevation[v];
    shuffled.range[i] = rows.range[v];
    shuffled.sample[i] = rows.sample[v];
  }
  for (auto& t : shuffled.mesh.triangles) t = Triangle(to_shuffled[t[0]], to_shuffled[t[1]], to_shuffled[t[2]]);
  std::shuffle(shuffled.mesh.triangles.begin(), shuffled.mesh.triangles.end(), rng);
  for (const terrain::PolarMesh* in : std::array<const terrain::PolarMesh*, 2>{&rows, &shuffled}) {
    SCOPED_TRACE(in == &rows ? "scan order" : "shuffled");
    const auto dec = terrain::decimate(*in, {});
    EXPECT_LT(dec.triangleCount(), in->triangleCount() / 3);
    // Each output vertex is an input vertex (by its sample), once.
    std::map<int, int> input_of_sample;
    for (std::size_t v = 0; v < in->vertexCount(); ++v) input_of_sample[in->sample[v]] = static_cast<int>(v);
    std::vector<char> seen(in->vertexCount(), 0);
    for (std::size_t v = 0; v < dec.vertexCount(); ++v) {
      const int i = input_of_sample.at(dec.sample[v]);
      ASSERT_FALSE(seen[i]) << v;
      seen[i] = 1;
      ASSERT_EQ(dec.mesh.vertices[v], in->mesh.vertices[i]) << v;
      ASSERT_EQ(dec.azimuth[v], in->azimuth[i]) << v;
      ASSERT_EQ(dec.elevation[v], in->elevation[i]) << v;
      ASSERT_EQ(dec.range[v], in->range[i]) << v;
    }
    EXPECT_EQ(test::checkEmbedding(dec).total(), 0u);
    const spatial::BoundCheck both = spatial::measureBound(in->mesh, dec.mesh, 0.02);
    EXPECT_LE(both.forward_max_m, 0.015 + 1e-6);
    EXPECT_LE(both.reverse_max_m, 0.015 + 1e-6) << both.reverse_samples << " samples";
  }
}

TEST(Decimation, ATargetReachedEarlyThinsTheWholeScanEvenly) {
  // Half the triangles of flat ground can go well within the bound, so the target stops the
  // decimation, not the bound. The vertices are tried in an order spread over the scan, so
  // every stretch of azimuth and every band of elevation keeps about the share the whole keeps
  // (a sweep, by columns or by rows, would leave the end of each sector untouched).
  const auto filtered = groundWithBoxScan();
  terrain::DecimationOptions o;
  o.target_ratio = 0.5;
  terrain::DecimationStats st;
  const auto dec = terrain::decimate(filtered, o, &st);
  ASSERT_TRUE(st.reached_target);
  EXPECT_NEAR(static_cast<double>(dec.triangleCount()), 0.5 * static_cast<double>(filtered.triangleCount()), 0.01 * static_cast<double>(filtered.triangleCount()));
  constexpr int kBins = 12;
  auto perBin = [&](const terrain::PolarMesh& m) {
    std::vector<double> n(kBins, 0);
    for (double az : m.azimuth) n[std::min(kBins - 1, static_cast<int>(az / (2 * M_PI) * kBins))] += 1;
    return n;
  };
  const auto before = perBin(filtered), after = perBin(dec);
  const double kept = static_cast<double>(dec.vertexCount()) / static_cast<double>(filtered.vertexCount());
  for (int b = 0; b < kBins; ++b) {
    ASSERT_GT(before[b], 100) << b;
    EXPECT_NEAR(after[b] / before[b], kept, 0.1) << "azimuth bin " << b << " of " << kBins;
  }
  // Elevation bands of equal vertex count in the filtered mesh.
  std::vector<double> el = filtered.elevation;
  std::sort(el.begin(), el.end());
  constexpr int kBands = 6;
  for (int b = 0; b < kBands; ++b) {
    const double lo = el[el.size() * b / kBands], hi = b + 1 < kBands ? el[el.size() * (b + 1) / kBands] : 10.0;
    auto count = [&](const terrain::PolarMesh& m) {
      return static_cast<double>(std::count_if(m.elevation.begin(), m.elevation.end(), [&](double e) { return e >= lo && e < hi; }));
    };
    EXPECT_NEAR(count(dec) / count(filtered), kept, 0.1) << "elevation band " << b << " of " << kBands;
  }
}

TEST(Decimation, StraightBoundaryThinsAndArcBoundaryChordsStayNearTheArc) {
  // A noise-free 60 degree scan of flat ground: its sides (constant azimuth) are straight in
  // 3D, so their vertices may go; its far edge (constant elevation, the last ring) is an arc,
  // whose chords cut into unseen ground by their sagitta and must stay within the bound of it.
  const TriangleMesh world = test::makePlane(40, 8, 0.0);
  const spatial::RayCaster caster(world);
  sim::LidarOptions lidar = sim::sensorPreset("sick360");
  lidar.range_noise_m = 0;
  lidar.azimuth_min_deg = -30;
  lidar.azimuth_fov_deg = 60;
  lidar.azimuth_step_deg = 0.5;
  lidar.max_range_m = 15;
  const auto filtered = terrain::filterArtifacts(terrain::triangulatePolar(sim::simulateScan(caster, sim::sensorPoseAt(caster, 0, 0, 0, 0.8), lidar)));
  const auto dec = terrain::decimate(filtered, {});
  ASSERT_GT(dec.triangleCount(), 0u);
  auto onSide = [](const terrain::PolarMesh& m) {
    std::size_t n = 0;
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
      double az = m.azimuth[v];
      if (az > M_PI) az -= 2 * M_PI;
      if (std::abs(az - (-30 * M_PI / 180)) < 1e-6) ++n;
    }
    return n;
  };
  EXPECT_GT(onSide(filtered), 40u);
  EXPECT_LT(onSide(dec), onSide(filtered) / 4) << "boundary vertices on a straight side should be decimated";
  // Every boundary edge of the result, sampled every 5 mm, within the bound of the filtered mesh.
  const spatial::MeshDistance near(filtered.mesh);
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : dec.mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  double worst = 0;
  std::size_t boundary_edges = 0;
  for (const auto& [e, count] : edges) {
    if (count != 1) continue;
    ++boundary_edges;
    const Point& a = dec.mesh.vertices[e.first];
    const Point& b = dec.mesh.vertices[e.second];
    const int n = 1 + static_cast<int>((b - a).norm() / 0.005);
    for (int i = 0; i <= n; ++i) worst = std::max(worst, near.distance(a + (b - a) * (double(i) / n), 1.0));
  }
  EXPECT_GT(boundary_edges, 10u);
  EXPECT_LE(worst, 0.015 + 1e-6);
}

class DecimationOnRealScan : public ::testing::TestWithParam<const char*> {};

TEST_P(DecimationOnRealScan, HoldsTheBoundBothWays) {
  // The OS0-128 capture caught a decimated surface 1.52 cm from the measurements when the
  // points were measured against their new triangles by the plain point-to-triangle distance.
  const std::string path = test::sharedData(GetParam());
  if (path.empty()) GTEST_SKIP() << "../shared/data/" << GetParam() << " is absent";
  const auto filtered = terrain::filterArtifacts(terrain::triangulatePolar(io::readScan(path)));
  terrain::DecimationOptions o;
  const auto dec = terrain::decimate(filtered, o);
  EXPECT_LT(dec.triangleCount(), filtered.triangleCount());
  const spatial::MeshDistance distance(dec.mesh);
  double worst = 0;
  for (const auto& p : filtered.mesh.vertices) worst = std::max(worst, distance.distance(p));
  EXPECT_LE(worst, o.max_error_m + 1e-6);
  const spatial::BoundCheck both = spatial::measureBound(filtered.mesh, dec.mesh, 0.05);
  EXPECT_LE(both.reverse_max_m, o.max_error_m + 1e-6) << both.reverse_samples << " samples";
  EXPECT_EQ(test::checkEmbedding(dec).total(), 0u);
}

INSTANTIATE_TEST_SUITE_P(SharedData, DecimationOnRealScan,
                         ::testing::Values("mrpt-vlp16-single-rotation/vlp16_scan.polar.csv",
                                           "ouster-sdk-range-images/OS-1-32-G_v2.1.1_1024x10.polar.csv",
                                           "ouster-sdk-range-images/OS-0-128-U1_v2.3.0_1024x10.polar.csv"));

TEST(MeshDistance, MatchesBruteForce) {
  const PolarScan scan = boxScan(0.0);
  const auto m = terrain::filterArtifacts(terrain::triangulatePolar(scan));
  const spatial::MeshDistance d(m.mesh);
  std::uint64_t state = 77;
  for (int i = 0; i < 200; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const Point p((state >> 40) % 1000 / 100.0 - 5, (state >> 20) % 1000 / 100.0 - 5, (state >> 10) % 100 / 100.0 - 1);
    EXPECT_NEAR(d.distance(p), bruteDistance(p, m.mesh), 2e-5) << "seed 77, sample " << i;
  }
}

TEST(Itm, AdjacencyAndSlopes) {
  TriangleMesh m;
  // Two triangles sharing an edge on a 45 degree ramp, one flat triangle beside.
  m.vertices = {Point(0, 0, 0), Point(1, 0, 1), Point(0, 1, 0), Point(1, 1, 1), Point(5, 5, 0), Point(6, 5, 0), Point(5, 6, 0)};
  m.triangles = {Triangle(0, 1, 2), Triangle(2, 1, 3), Triangle(4, 5, 6)};
  const terrain::Itm itm = terrain::buildItm(m);
  EXPECT_EQ(itm.neighbours[0][1], 1);  // edge 1 -> 2 of triangle 0
  EXPECT_EQ(itm.neighbours[1][0], 0);
  EXPECT_EQ(itm.neighbours[2][0], -1);
  EXPECT_NEAR(itm.slope[0], M_PI / 4, 1e-12);
  EXPECT_NEAR(itm.slope[2], 0, 1e-12);
  EXPECT_NEAR(itm.area[2], 0.5, 1e-12);
  EXPECT_GT(itm.normal[0].z(), 0);
  EXPECT_TRUE(itm.centroid[2].isApprox(Point(16.0 / 3, 16.0 / 3, 0)));
}

}  // namespace
}  // namespace itmnav
