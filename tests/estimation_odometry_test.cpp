// Odometry's covariance: how it grows and resets, and that it is consistent with the drift
// measured on the simulated rover (the normalised error squared averages close to its six
// degrees of freedom over the odometry experiment's closed loops).
#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/geometry.h"
#include "itmnav/estimation/odometry.h"
#include "itmnav/experiments/navigation_experiments.h"

namespace itmnav {
namespace {

ProprioceptiveReading moving(double t, double left, double right, double yaw_rate) {
  ProprioceptiveReading r;
  r.time_s = t;
  r.left_m = left;
  r.right_m = right;
  r.gyro = Vector(0, 0, yaw_rate);
  return r;
}

TEST(OdometryCovariance, GrowsWithDistanceAndRotationAndResetsAtRest) {
  estimation::Odometry odo(Pose::Identity(), moving(0, 0, 0, 0));
  EXPECT_NEAR(odo.estimate().covariance.norm(), 0.0, 1e-15);
  double previous = 0;
  for (int k = 1; k <= 100; ++k) {  // 10 m straight ahead
    odo.update(moving(0.1 * k, 0.1 * k, 0.1 * k, 0));
    const double along = odo.estimate().covariance(0, 0);
    EXPECT_GT(along, previous);
    previous = along;
  }
  const estimation::OdometryNoise n;
  EXPECT_NEAR(odo.estimate().covariance(0, 0), n.sigma_along * n.sigma_along * 10, 1e-9);
  // Yaw grows with the turn, then the compass resets it and its correlation with position.
  const double yaw_before = odo.estimate().covariance(5, 5);
  for (int k = 1; k <= 20; ++k) odo.update(moving(10 + 0.1 * k, 10, 10, 0.5));  // 1 rad in place
  EXPECT_GT(odo.estimate().covariance(5, 5), yaw_before + 0.9 * n.sigma_yaw_per_rad * n.sigma_yaw_per_rad);
  ProprioceptiveReading rest = moving(13, 10, 10, 0);
  rest.at_rest = true;
  rest.accel = Vector(0, 0, 9.81);
  rest.compass_yaw = 1.0;
  const double x_before = odo.estimate().covariance(0, 0);
  odo.update(rest);
  const Matrix6 c = odo.estimate().covariance;
  EXPECT_NEAR(c(5, 5), n.compass_sigma_rad * n.compass_sigma_rad, 1e-15);
  EXPECT_NEAR(c(3, 3), n.level_sigma_rad * n.level_sigma_rad, 1e-15);
  EXPECT_NEAR((c.block<3, 3>(0, 3).norm()), 0.0, 1e-15);
  EXPECT_NEAR(c(0, 0), x_before, 1e-12);  // a reset of the attitude leaves the position's drift alone
  EXPECT_GT(c(0, 0) + c(1, 1), 0.9 * n.sigma_along * n.sigma_along * 10);  // position keeps its drift
}

TEST(OdometryCovariance, CorrectionReplacesTheEstimate) {
  estimation::Odometry odo(Pose::Identity(), moving(0, 0, 0, 0));
  for (int k = 1; k <= 50; ++k) odo.update(moving(0.1 * k, 0.1 * k, 0.1 * k, 0));
  PoseWithCovariance fix;
  fix.pose = makePose(Point(1, 2, 0), 0.5);
  fix.covariance = Matrix6::Identity() * 1e-4;
  odo.correct(fix);
  EXPECT_NEAR((odo.pose().translation() - Point(1, 2, 0)).norm(), 0.0, 1e-12);
  odo.update(moving(5.1, 5.1, 5.1, 0));  // 0.1 m more along the corrected heading
  EXPECT_NEAR(odo.pose().translation().x(), 1 + 0.1 * std::cos(0.5), 1e-9);
  EXPECT_GT(odo.estimate().covariance(0, 0), 1e-4);
}

TEST(OdometryCovariance, ConsistentWithTheDriftOfTheSimulatedRover) {
  // A seed the constants were not measured on (they come from seeds 1-5; DESIGN.md).
  experiments::OdometryExperimentOptions o;
  o.runs = 40;
  o.seed = 11;
  const nlohmann::json r = experiments::runOdometryExperiment(o);
  const double nees = r["nees_mean"].get<double>();
  // 40 draws of a chi-square with 6 degrees of freedom average 6 +- 0.55: a covariance off by
  // a factor of two in variance lands outside.
  EXPECT_GT(nees, 6 * 0.6) << r["nees_per_axis_mean"].dump();
  EXPECT_LT(nees, 6 * 1.5) << r["nees_per_axis_mean"].dump();
  for (int k = 0; k < 6; ++k) {
    EXPECT_GT(r["nees_per_axis_mean"][k].get<double>(), 0.15) << "axis " << k;
    EXPECT_LT(r["nees_per_axis_mean"][k].get<double>(), 3.0) << "axis " << k;
  }
}

}  // namespace
}  // namespace itmnav
