// The heading a run of scan matches carries, and the attitude readings at rest that anchor it.
#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/atlas/atlas.h"
#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/navigation/attitude_anchor.h"
#include "itmnav/navigation/map_store.h"

using namespace itmnav;

namespace {

double yawOf(const Pose& p) { return rollPitchYaw(p.linear()).z(); }

}  // namespace

TEST(AttitudeAnchor, ARunOfExactMatchesTakesTheMeanOfItsCompassReadingsAndItsLateralDriftGoes) {
  // Maps 5 m apart along x, truly heading 0. The first map's compass read 1 degree off; the
  // matches between maps are exact (their own tiny covariance), so without more every map keeps
  // that degree and the last of 9, 40 m on, lies 0.70 m to the side.
  TriangleMesh square;
  square.vertices = {Point(-1, -1, -0.8), Point(1, -1, -0.8), Point(1, 1, -0.8), Point(-1, 1, -0.8)};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  atlas::Atlas db = atlas::Atlas::inMemory();
  navigation::AtlasMapStore store(db, {"test", false, 0});
  const double off = 1.0 * kDegree, sigma_compass = 0.0095, sigma_level = 0.002;
  Tangent6 var;
  var << 1e-4, 1e-4, 1e-4, sigma_level * sigma_level, sigma_level * sigma_level, sigma_compass * sigma_compass;
  const int n = 9;
  navigation::AttitudeAnchor anchor;
  for (int k = 0; k < n; ++k) {
    const Pose truth = makePose(Point(5.0 * k, 0, 0.8), 0);
    // The odometry estimate at rest: where the exact chain from a heading 1 degree off puts it;
    // its attitude is what it read at rest (the first map's 1 degree off, then the truth).
    const Pose chained = makePose(Point(5.0 * k * std::cos(off), 5.0 * k * std::sin(off), 0.8), off);
    const Pose read = makePose(chained.translation(), k == 0 ? off : 0.0);
    const int id = store.add(square, withDiagonalCovariance(read, var));
    if (k == 0) {
      anchor.startRun(id, read.linear(), var.tail<3>().asDiagonal());
      continue;
    }
    store.relate(id - 1, id, withDiagonalCovariance(makePose(Point(5, 0, 0), 0), Tangent6::Constant(1e-10)), "icp");
    EXPECT_NEAR(yawOf(store.estimate(id).pose), yawOf(store.estimate(0).pose), 1e-6) << "the chain carries the first map's heading";
    anchor.extendRun(id, read.linear(), var.tail<3>().asDiagonal());
    anchor.anchor(store);
    // The first map now heads as the mean of the k + 1 readings: off / (k + 1).
    EXPECT_NEAR(yawOf(store.estimate(0).pose), off / (k + 1), 1e-4 * off) << "after map " << id;
    EXPECT_NEAR(store.estimate(0).pose.translation().x(), 0, 1e-9) << "it turns about its own origin";
    (void)truth;
  }
  EXPECT_EQ(anchor.runStart(), 0);
  EXPECT_EQ(anchor.runLength(), static_cast<std::size_t>(n));
  const Pose last = store.estimate(n - 1).pose;
  EXPECT_NEAR(yawOf(last), off / n, 1e-4 * off);
  EXPECT_NEAR(last.translation().y(), 40 * std::sin(off / n), 1e-3);  // 7.8 cm instead of 70 cm
  EXPECT_LT(std::abs(last.translation().y()), 0.08);
  // The first map's rotation is as certain as all the readings together.
  EXPECT_NEAR(store.estimate(0).covariance(5, 5), sigma_compass * sigma_compass / n, 1e-3 * sigma_compass * sigma_compass);

  // A map whose match was refused starts a new run; turning a map without an odometry
  // relation is refused by name.
  anchor.startRun(n - 1, last.linear(), var.tail<3>().asDiagonal());
  EXPECT_EQ(anchor.runStart(), n - 1);
  EXPECT_EQ(anchor.runLength(), 1u);
  EXPECT_THROW(store.turnAtItsOrigin(n + 5, Vector::Zero(), Eigen::Matrix3d::Identity()), InvalidArgument);
}
