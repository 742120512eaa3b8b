#include "itmnav/estimation/odometry.h"

#include <cmath>

#include "itmnav/core/geometry.h"

namespace itmnav::estimation {
Odometry::Odometry(const Pose& initial, const ProprioceptiveReading& first, const OdometryOptions& options)
    : options_(options), pose_(initial), last_(first) {
  const OdometryNoise& n = options_.noise;
  Tangent6 v;
  v << Vector::Constant(n.initial_sigma_m * n.initial_sigma_m), Vector::Constant(n.initial_sigma_rad * n.initial_sigma_rad);
  covariance_ = v.asDiagonal();
  update(first);
}

Vector Odometry::rollPitchYaw() const { return itmnav::rollPitchYaw(pose_.linear()); }

void Odometry::correct(const PoseWithCovariance& corrected) {
  pose_ = corrected.pose;
  covariance_ = corrected.covariance;
}

void Odometry::propagateCovariance(const Pose& increment, double distance, double turned) {
  const OdometryNoise& n = options_.noise;
  // T_new = T_old * D: the old body-frame error seen from the new body frame, plus the step's own.
  const Matrix6 ad = adjoint(increment.inverse());
  Tangent6 q;
  q << n.sigma_along * n.sigma_along * distance, n.sigma_lateral * n.sigma_lateral * distance,
      n.sigma_vertical * n.sigma_vertical * distance, n.sigma_tilt * n.sigma_tilt * distance, n.sigma_tilt * n.sigma_tilt * distance,
      n.sigma_yaw_per_m * n.sigma_yaw_per_m * distance + n.sigma_yaw_per_rad * n.sigma_yaw_per_rad * turned;
  covariance_ = ad * covariance_ * ad.transpose();
  covariance_.diagonal() += q;
}

void Odometry::resetAtRest(bool levelled, bool compass) {
  const OdometryNoise& n = options_.noise;
  // The reset angles come from gravity and the compass, independent of the drift so far.
  auto reset = [&](int k, double sigma) {
    covariance_.row(k).setZero();
    covariance_.col(k).setZero();
    covariance_(k, k) = sigma * sigma;
  };
  if (levelled) {
    reset(3, n.level_sigma_rad);
    reset(4, n.level_sigma_rad);
  }
  if (compass) reset(5, n.compass_sigma_rad);
}

void Odometry::update(const ProprioceptiveReading& r) {
  const double dt = r.time_s - last_.time_s;
  const double dl = r.left_m - last_.left_m, dr = r.right_m - last_.right_m;
  const double d = 0.5 * (dl + dr);
  if (dt > 0 && !r.at_rest) {
    const Pose before_pose = pose_;
    // Attitude first (mid-point rule for the position would need the rates twice).
    Eigen::Matrix3d rot = pose_.linear();
    const Eigen::Matrix3d before = rot;
    if (options_.use_gyro) {
      const Vector w = (r.gyro - gyro_bias_) * dt;
      if (w.norm() > 0) rot = rot * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    } else {
      rot = Eigen::AngleAxisd((dr - dl) / options_.track_m, Vector::UnitZ()).toRotationMatrix() * rot;
    }
    const Eigen::Matrix3d mid = Eigen::Quaterniond(before).slerp(0.5, Eigen::Quaterniond(rot)).toRotationMatrix();
    pose_.translation() += mid * Vector(d, 0, 0);
    pose_.linear() = rot;
    distance_ += std::abs(d);
    const Pose increment = before_pose.inverse() * pose_;
    propagateCovariance(increment, std::abs(d), Eigen::AngleAxisd(increment.linear()).angle());
  }
  if (r.at_rest) {
    Vector rpy = rollPitchYaw();
    const bool levelled = options_.level_at_rest && r.accel.norm() > 1e-6;
    if (levelled) {
      const Vector a = r.accel;  // at rest: gravity, R^T e_z * g
      rpy.x() = std::atan2(a.y(), a.z());
      rpy.y() = std::atan2(-a.x(), std::hypot(a.y(), a.z()));
    }
    const bool compass = options_.compass_at_rest && r.compass_yaw.has_value();
    if (compass) rpy.z() = *r.compass_yaw;
    if (options_.gyro_bias_at_rest) gyro_bias_ = r.gyro;
    pose_.linear() = makePose(Point::Zero(), rpy.z(), rpy.y(), rpy.x()).linear();
    resetAtRest(levelled, compass);
  }
  last_ = r;
}

}  // namespace itmnav::estimation
