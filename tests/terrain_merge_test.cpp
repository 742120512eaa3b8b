// Scan merging (paper Fig. 14) and the coverage it relies on.
#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/core/planar.h"
#include "itmnav/core/geometry.h"
#include "itmnav/spatial/mesh_distance.h"
#include "itmnav/terrain/scan_merge.h"
#include "itmnav/terrain/scan_to_itm.h"
#include "itmnav/terrain/xy_coverage.h"
#include "test_util.h"

using namespace itmnav;

namespace {

TriangleMesh twoTriangleSquare(double x0, double y0, double x1, double y1) {
  TriangleMesh m;
  m.vertices = {Point(x0, y0, 0), Point(x1, y0, 0), Point(x1, y1, 0), Point(x0, y1, 0)};
  m.triangles = {Triangle(0, 1, 2), Triangle(0, 2, 3)};
  return m;
}

// A crop keeps, in the source's own frame, exactly the triangles with a corner within the radius
// of the centre (x, y in the common frame), and only the vertices they use; a merge of crops
// not decimated is the filtered merge.
TEST(ScanMerge, ACropKeepsTheTrianglesNearThePointAndAnUndecimatedMergeIsTheFilteredOne) {
  const PolarScan scan = test::boxScan(0.005);
  const terrain::ItmPipelineResult r = terrain::buildItmFromScan(scan);
  Pose pose = Pose::Identity();
  pose.translation() = Point(2, -1, 0.8);
  const terrain::MergeSource whole{r.filtered.mesh, pose};
  const Point centre(3, -1, 0);
  const double radius = 1.5;
  const terrain::MergeSource crop = terrain::cropSource(whole, centre, radius);
  std::size_t expected = 0;
  for (const Triangle& t : whole.mesh.triangles) {
    bool near = false;
    for (int k = 0; k < 3; ++k) near = near || xyDistance(pose * whole.mesh.vertices[t[k]], centre) <= radius;
    expected += near;
  }
  ASSERT_GT(expected, 0u);
  ASSERT_LT(expected, whole.mesh.triangles.size());
  EXPECT_EQ(crop.mesh.triangles.size(), expected);
  EXPECT_TRUE(crop.pose.isApprox(pose));
  std::vector<char> used(crop.mesh.vertices.size(), 0);
  for (const Triangle& t : crop.mesh.triangles) {
    bool near = false;
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(static_cast<std::size_t>(t[k]), crop.mesh.vertices.size());
      used[static_cast<std::size_t>(t[k])] = 1;
      near = near || xyDistance(pose * crop.mesh.vertices[t[k]], centre) <= radius;
    }
    EXPECT_TRUE(near);
  }
  for (char u : used) EXPECT_TRUE(u);
  EXPECT_TRUE(terrain::cropSource(whole, Point(100, 100, 0), 1).mesh.triangles.empty());

  terrain::MergeOptions keep_all;
  keep_all.decimate = false;
  const terrain::MergeResult m = terrain::mergeScans({crop}, keep_all);
  EXPECT_EQ(m.merged.triangleCount(), m.filtered.triangleCount());
  EXPECT_EQ(m.stats.decimation.triangles_in, 0u);
}

/// Flat ground over [x0, x1] x [y0, y1] on a grid of `step` metres, seen by a sensor at `sensor`
/// (its frame: the mesh's vertices are relative to it).
terrain::MergeSource flatGroundSeenFrom(double x0, double y0, double x1, double y1, double step, const Point& sensor) {
  terrain::MergeSource s;
  s.pose = Pose::Identity();
  s.pose.translation() = sensor;
  const int nx = static_cast<int>(std::lround((x1 - x0) / step)), ny = static_cast<int>(std::lround((y1 - y0) / step));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) s.mesh.vertices.push_back(Point(x0 + i * step, y0 + j * step, 0) - sensor);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      s.mesh.triangles.push_back(Triangle(v, v + 1, v + nx + 2));
      s.mesh.triangles.push_back(Triangle(v, v + nx + 2, v + nx + 1));
    }
  return s;
}

}  // namespace

// Two scans of flat ground, [0,2]^2 seen from (0,0) and [1,3]^2 from (3,3): their outlines cross
// at (2,1) and (1,2), on the line where the sensors are equally near. The merge covers all the
// ground either saw (none is lost where the outlines cross) and none that neither
// saw; the several-coverage shadow measure says the same.
TEST(ScanMerge, TwoScansOfFlatGroundMergeIntoTheirUnionAndTheShadowNeitherSawIsMeasured) {
  const terrain::MergeSource a = flatGroundSeenFrom(0, 0, 2, 2, 0.1, Point(0, 0, 0.8));
  const terrain::MergeSource b = flatGroundSeenFrom(1, 1, 3, 3, 0.1, Point(3, 3, 0.8));
  terrain::MergeOptions o;
  o.decimate = false;
  const terrain::MergeResult m = terrain::mergeScans({a, b}, o);
  const terrain::XyCoverage ca(transformed(a.mesh, a.pose)), cb(transformed(b.mesh, b.pose));
  const terrain::XyCoverage merged(terrain::worldFrameMesh(m.filtered));
  EXPECT_NEAR(terrain::areaOutside(ca, {&merged}, 0.005) + terrain::areaOutside(cb, {&merged}, 0.005), 0, 1e-4);
  EXPECT_EQ(terrain::areaOutside(merged, {&ca, &cb}, 0.005), 0.0);
  // Within 4 m of (1.5, 1.5), inside [0,3]^2: ground neither saw is the two unit squares.
  Bounds world;
  world.add(Point(0, 0, 0));
  world.add(Point(3, 3, 0));
  EXPECT_NEAR(terrain::uncoveredAreaInDisk({&ca, &cb}, Point(1.5, 1.5, 0), 4, 0.005, &world), 2.0, 0.02);
  EXPECT_NEAR(terrain::uncoveredAreaInDisk(merged, Point(1.5, 1.5, 0), 4, 0.005, &world), 2.0, 0.02);
}

TEST(XyCoverage, UncoveredAreaIsTheTrianglesAreaOutsideTheUnion) {
  // Two unit squares side by side, [0,1]x[0,1] and [1,2]x[0,1]: the second's triangles wound
  // the other way, and a flat (vertical) triangle and an overlapping one added to the first.
  TriangleMesh a = twoTriangleSquare(0, 0, 1, 1);
  a.vertices.push_back(Point(0.5, 0.5, 0));
  a.vertices.push_back(Point(0.5, 0.5, 1));
  a.triangles.push_back(Triangle(0, 4, 5));          // flat seen from above: covers nothing
  a.triangles.push_back(Triangle(0, 2, 1));          // the first triangle again, wound the other way
  TriangleMesh b = twoTriangleSquare(1, 0, 2, 1);
  for (Triangle& t : b.triangles) std::swap(t[1], t[2]);
  const terrain::XyCoverage ca(a), cb(b);
  EXPECT_NEAR(ca.projectedArea(), 1.5, 1e-12);
  EXPECT_TRUE(ca.covers(Point(0.3, 0.9, 5)));
  EXPECT_TRUE(ca.covers(Point(1, 1, 0)));  // on the boundary
  EXPECT_FALSE(ca.covers(Point(1.2, 0.5, 0)));
  EXPECT_TRUE(cb.covers(Point(1.2, 0.5, 0)));

  // A triangle over both squares and beyond: (0.5, 0.5) - (2.5, 0.5) - (0.5, 1.5).
  const Point p(0.5, 0.5, 0), q(2.5, 0.5, 0), r(0.5, 1.5, 0);
  const double whole = 1.0;  // 2 x 1 / 2
  // Inside y <= 1: the part of the triangle under y = 1 is a trapezoid of height 0.5 between
  // widths 2 and 1 (area 0.75), of which x in [0.5, 2] is covered: the piece beyond x = 2 is the
  // corner triangle x + 2 (y - 0.5) <= 2.5, x >= 2, y <= 1: legs 0.5 and 0.25 (area 0.0625).
  const double covered_both = 0.75 - 0.0625;
  EXPECT_NEAR(terrain::uncoveredArea({&ca, &cb}, p, q, r), whole - covered_both, 1e-9);
  // The first square alone covers x <= 1, y <= 1 of it: a rectangle 0.5 x 0.5 (0.25).
  EXPECT_NEAR(terrain::uncoveredArea({&ca}, p, q, r), whole - 0.25, 1e-9);
  EXPECT_NEAR(terrain::uncoveredArea({&ca, &cb}, Point(0.1, 0.1, 0), Point(1.9, 0.2, 3), Point(1.0, 0.9, -2)), 0, 1e-12);
  EXPECT_NEAR(terrain::uncoveredArea({}, p, q, r), whole, 1e-12);

  // Sampled areas agree with the exact ones to the sampling's resolution.
  EXPECT_NEAR(terrain::uncoveredAreaInDisk(ca, Point(0.5, 0.5, 0), 0.4, 0.005), 0, 1e-9);
  const double outside = terrain::uncoveredAreaInDisk(ca, Point(1, 0.5, 0), 0.4, 0.002);
  EXPECT_NEAR(outside, M_PI * 0.16 / 2, 0.005);  // the half disk beyond x = 1
  Bounds within;
  within.add(Point(0, 0, 0));
  within.add(Point(1.2, 1, 0));
  EXPECT_NEAR(terrain::uncoveredAreaInDisk(ca, Point(1, 0.5, 0), 0.4, 0.002, &within), 0.1531, 0.003);  // the slice 1 < x <= 1.2
  EXPECT_NEAR(terrain::areaOutside(cb, {&ca}, 0.01), 1.0, 0.02);
  EXPECT_NEAR(terrain::areaOutside(ca, {&ca, &cb}, 0.01), 0, 1e-12);
}

TEST(ScanMerge, TwoScansOfARockFillEachOthersShadowAndCreateNoSurfaceNeitherSaw) {
  // A 1 m box on flat ground seen from 4 m either side: each scan's shadow behind the box is
  // open ground the other saw.
  const test::BoxScanPair scans = test::boxScansFromEitherSide();
  const PolarScan &sa = scans.a, &sb = scans.b;
  const Pose &pa = scans.pa, &pb = scans.pb;
  const terrain::ItmPipelineResult ia = terrain::buildItmFromScan(sa), ib = terrain::buildItmFromScan(sb);

  const terrain::MergeResult m = terrain::mergeScans({{ia.filtered.mesh, pa}, {ib.filtered.mesh, pb}});
  ASSERT_GT(m.merged.triangleCount(), 100u);
  ASSERT_EQ(m.source.size(), m.merged.vertexCount());
  int from_a = 0, from_b = 0;
  for (int s : m.source) (s == 0 ? from_a : from_b) += 1;
  EXPECT_GT(from_a, 50);
  EXPECT_GT(from_b, 50);
  EXPECT_GT(m.stats.sources[0].points_kept, 0u);
  EXPECT_LT(m.stats.sources[0].points_kept, m.stats.sources[0].points);  // the other saw some of its ground nearer

  const TriangleMesh merged = terrain::worldFrameMesh(m.merged);
  const terrain::XyCoverage single(transformed(ia.decimated.mesh, pa)), joined(merged);
  const terrain::XyCoverage seen_a(transformed(ia.filtered.mesh, pa)), seen_b(transformed(ib.filtered.mesh, pb));
  // A's shadow behind the box (x in 0.6..2.5, |y| < 0.3) is B's open ground.
  int shadow_a = 0, filled = 0;
  for (double x = 0.7; x < 2.5; x += 0.1)
    for (double y = -0.25; y <= 0.25; y += 0.05) {
      const Point p(x, y, 0);
      if (!single.covers(p)) ++shadow_a;
      if (!single.covers(p) && joined.covers(p)) ++filled;
    }
  EXPECT_GT(shadow_a, 100);
  EXPECT_GE(filled, shadow_a * 9 / 10);
  const double before = terrain::uncoveredAreaInDisk(single, pa.translation(), 6, 0.02);
  const double after = terrain::uncoveredAreaInDisk(joined, pa.translation(), 6, 0.02);
  EXPECT_LT(after, 0.6 * before) << "shadow near A: " << before << " m^2 alone, " << after << " m^2 merged";

  // No surface where neither scan saw: exactly (each kept triangle) and by dense sampling.
  for (const Triangle& t : merged.triangles)
    ASSERT_LE(terrain::uncoveredArea({&seen_a, &seen_b}, merged.vertices[t[0]], merged.vertices[t[1]], merged.vertices[t[2]]), 1e-8);
  EXPECT_EQ(terrain::areaOutside(joined, {&seen_a, &seen_b}, 0.01), 0.0);

  // The bound holds both ways against every point that went into the merge.
  const spatial::BoundCheck check = spatial::measureBound(terrain::worldFrameMesh(m.filtered), merged, 0.02);
  EXPECT_LE(check.forward_max_m, 0.015 + 1e-6);
  EXPECT_LE(check.reverse_max_m, 0.015 + 1e-6);
  EXPECT_LE(m.stats.decimation.max_assigned_error_m, 0.015);
  // Decimation did its work.
  EXPECT_LT(m.merged.triangleCount(), m.filtered.triangleCount() / 2);
}

TEST(ScanMerge, OneScanAloneStaysOnItsOwnGroundAndBadInputIsRefused) {
  const PolarScan scan = test::boxScan(0.005);
  const terrain::ItmPipelineResult r = terrain::buildItmFromScan(scan);
  Pose pose = Pose::Identity();
  pose.translation() = Point(2, -1, 0.8);
  const terrain::MergeResult m = terrain::mergeScans({{r.filtered.mesh, pose}});
  ASSERT_GT(m.merged.triangleCount(), 0u);
  for (int s : m.source) EXPECT_EQ(s, 0);
  const terrain::XyCoverage seen(transformed(r.filtered.mesh, pose)), joined(terrain::worldFrameMesh(m.merged));
  EXPECT_EQ(terrain::areaOutside(joined, {&seen}, 0.01), 0.0);
  EXPECT_EQ(m.stats.sources[0].points_kept, m.stats.sources[0].points);

  EXPECT_THROW(terrain::mergeScans({}), InvalidArgument);
  terrain::MergeOptions bad;
  bad.quantum_m = 0;
  EXPECT_THROW(terrain::mergeScans({{r.filtered.mesh, pose}}, bad), InvalidArgument);
  bad = {};
  bad.decimation.max_error_m = -1;
  EXPECT_THROW(terrain::mergeScans({{r.filtered.mesh, pose}}, bad), InvalidArgument);
}
