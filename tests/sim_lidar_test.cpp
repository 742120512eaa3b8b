#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"
#include "test_util.h"

namespace itmnav {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(Lidar, FlatPlaneGivesAnalyticRangesWithinNoise) {
  const TriangleMesh plane = test::makePlane(40, 8, 0.0);
  const spatial::RayCaster caster(plane);
  sim::LidarOptions o = sim::sensorPreset("sick360");
  o.azimuth_step_deg = 2;
  o.elevation_step_deg = 1;
  const double h = 0.8;
  const Pose pose = sim::sensorPoseAt(caster, 0.0, 0.0, 0.0, h);
  EXPECT_NEAR(pose.translation().z(), h, 1e-6);
  const PolarScan scan = sim::simulateScan(caster, pose, o);
  ASSERT_GT(scan.samples.size(), 1000u);
  double sum = 0, sum_sq = 0;
  for (const auto& s : scan.samples) {
    ASSERT_LT(s.elevation, 0);
    const double expected = h / std::sin(-s.elevation);
    ASSERT_LE(expected, o.max_range_m + 5 * o.range_noise_m);
    ASSERT_GE(expected, o.min_range_m - 5 * o.range_noise_m);
    const double err = s.range - expected;
    EXPECT_LT(std::abs(err), 6 * o.range_noise_m);
    sum += err;
    sum_sq += err * err;
  }
  const double n = static_cast<double>(scan.samples.size());
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum_sq / n), o.range_noise_m, 0.002);
  // Every downward direction within range returns: nothing is lost on open ground.
  // Rows within 5 noise sigmas of the range limits may or may not return.
  std::size_t surely = 0, maybe = 0;
  const double margin = 5 * o.range_noise_m;
  for (int r = 0; r < scan.rows; ++r) {
    const double el = (o.elevation_max_deg - r * o.elevation_step_deg) * kDeg;
    if (el >= 0) continue;
    const double range = h / std::sin(-el);
    if (range > o.min_range_m + margin && range < o.max_range_m - margin) surely += scan.cols;
    if (range > o.min_range_m - margin && range < o.max_range_m + margin) maybe += scan.cols;
  }
  EXPECT_GE(scan.samples.size(), surely);
  EXPECT_LE(scan.samples.size(), maybe);
}

TEST(Lidar, BoxOnPlaneCastsShadowOfExpectedExtent) {
  TriangleMesh world = test::makePlane(40, 8, 0.0);
  const double d = 5.0, w = 0.4, b = 0.5, hb = 0.4, h = 0.8;  // box x in [d, d+w], y in [-b, b]
  test::appendBox(world, Point(d, -b, -0.1), Point(d + w, b, hb));
  const spatial::RayCaster caster(world);
  sim::LidarOptions o = sim::sensorPreset("sick360");
  o.range_noise_m = 0;
  o.azimuth_step_deg = 0.5;
  o.elevation_step_deg = 0.1;
  const PolarScan scan = sim::simulateScan(caster, sim::sensorPoseAt(caster, 0, 0, 0, h), o);
  const double shadow_end = (d + w) * h / (h - hb);  // rays over the back top edge land here
  const double half_angle = std::atan(b / (d + w));  // azimuthal extent of the far edge
  int in_shadow = 0, beyond = 0, beside = 0;
  for (const auto& s : scan.samples) {
    const Point p = scan.sensor_pose * polarToCartesian(s);
    if (std::abs(p.z()) > 0.02) continue;  // not ground
    const double az = wrapPi(s.azimuth);
    const double radial = p.head<2>().norm();
    if (std::abs(az) < 0.8 * half_angle && radial > d / std::cos(az) + 0.05 && radial < 0.97 * shadow_end / std::cos(az)) {
      ++in_shadow;
    }
    if (std::abs(az) < 0.8 * half_angle && radial > 1.03 * shadow_end && radial < shadow_end + 1.0) ++beyond;
    if (std::abs(az) > 1.5 * std::atan(b / d) && std::abs(az) < 0.5 && radial > d + 0.5 && radial < shadow_end - 0.5) ++beside;
  }
  EXPECT_EQ(in_shadow, 0) << "ground returns inside the shadow";
  EXPECT_GT(beyond, 20) << "the ground reappears past the shadow's end at " << shadow_end << " m";
  EXPECT_GT(beside, 100) << "ground beside the box is seen";
}

TEST(Lidar, SamplesAreOrganizedAndSeedDeterministic) {
  const TriangleMesh plane = test::makePlane(20, 4, 0.0);
  const spatial::RayCaster caster(plane);
  sim::LidarOptions o = sim::sensorPreset("ilris3d");
  o.azimuth_step_deg = o.elevation_step_deg = 1.0;
  const Pose pose = sim::sensorPoseAt(caster, 0, 0, 0.3, 1.0);
  const PolarScan a = sim::simulateScan(caster, pose, o);
  const PolarScan b = sim::simulateScan(caster, pose, o);
  ASSERT_TRUE(a.organized());
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].range, b.samples[i].range);
    EXPECT_GE(a.samples[i].row, 0);
    EXPECT_LT(a.samples[i].col, a.cols);
    // ILRIS: 40 deg field of view about the heading.
    const double az = wrapPi(a.samples[i].azimuth);
    EXPECT_LE(std::abs(az), 20.0 * kDeg + 1e-9);
  }
  EXPECT_EQ(a.cols, 41);
}

TEST(Lidar, BadOptionsAndPositionsAreErrors) {
  const spatial::RayCaster caster(test::makePlane(5, 2, 0));
  EXPECT_THROW(sim::sensorPreset("kinect"), InvalidArgument);
  EXPECT_THROW(sim::sensorPoseAt(caster, 50, 50, 0, 0.8), InvalidArgument);
  sim::LidarOptions o;
  o.azimuth_step_deg = 0;
  EXPECT_THROW(sim::simulateScan(caster, Pose::Identity(), o), InvalidArgument);
}

TEST(Lidar, Sick360OnMetTerrainIsPaperSized) {
  sim::TerrainOptions t;
  t.cell_m = 0.1;
  const sim::World w = sim::makeMetWorld(1, t);
  const spatial::RayCaster caster(w.mesh);
  const PolarScan s = sim::simulateScan(caster, sim::sensorPoseAt(caster, 30, 15, 0, 0.8), sim::sensorPreset("sick360"));
  // The paper's SICK scans: 111,000 points on average (std 10,300).
  EXPECT_GT(s.samples.size(), 80000u);
  EXPECT_LT(s.samples.size(), 140000u);
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(RayCaster, HeightAtNeverSlipsThroughSharedEdges) {
  // A vertical ray exactly on a diagonal or a grid line of a split-quad mesh hits it.
  const TriangleMesh plane = test::makePlane(2.0, 40, 0.25);
  const spatial::RayCaster caster(plane);
  int misses = 0, casts = 0;
  for (int i = -39; i < 40; ++i)
    for (int j = -39; j < 40; ++j) {
      const double x = i * 0.05, y = j * 0.05;  // grid vertices; edge midpoints; diagonal points
      for (const auto& p : {std::array<double, 2>{x, y}, {x + 0.025, y}, {x + 0.025, y + 0.025}}) {
        ++casts;
        const auto h = caster.heightAt(p[0], p[1]);
        if (!h) ++misses;
        else EXPECT_NEAR(*h, 0.25, 1e-5);  // Embree works in floats
      }
    }
  EXPECT_EQ(misses, 0) << casts << " casts";
  EXPECT_FALSE(caster.heightAt(5, 5).has_value());  // off the mesh is still a miss
}

}  // namespace
}  // namespace itmnav
