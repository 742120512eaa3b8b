#include "itmnav/estimation/odometry.h"

#include <cmath>

#include "itmnav/core/geometry.h"

namespace itmnav::estimation {
Odometry::Odometry(const Pose& initial, const ProprioceptiveReading& first, const OdometryOptions& options)
    : options_(options), pose_(initial), last_(first) {
  update(first);
}

Vector Odometry::rollPitchYaw() const { return itmnav::rollPitchYaw(pose_.linear()); }

void Odometry::update(const ProprioceptiveReading& r) {
  const double dt = r.time_s - last_.time_s;
  const double dl = r.left_m - last_.left_m, dr = r.right_m - last_.right_m;
  const double d = 0.5 * (dl + dr);
  if (dt > 0 && !r.at_rest) {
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
  }
  if (r.at_rest) {
    Vector rpy = rollPitchYaw();
    if (options_.level_at_rest && r.accel.norm() > 1e-6) {
      const Vector a = r.accel;  // at rest: gravity, R^T e_z * g
      rpy.x() = std::atan2(a.y(), a.z());
      rpy.y() = std::atan2(-a.x(), std::hypot(a.y(), a.z()));
    }
    if (options_.compass_at_rest && r.compass_yaw) rpy.z() = *r.compass_yaw;
    if (options_.gyro_bias_at_rest) gyro_bias_ = r.gyro;
    pose_.linear() = makePose(Point::Zero(), rpy.z(), rpy.y(), rpy.x()).linear();
  }
  last_ = r;
}

}  // namespace itmnav::estimation
