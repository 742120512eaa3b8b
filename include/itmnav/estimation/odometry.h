// 6-DOF odometry (paper §3.1): wheel encoders for distance, gyros for attitude (skid-steer
// slips in turns, so encoder yaw is poor), accelerometers resetting roll and pitch from
// gravity at rest, the compass resetting yaw at rest. At rest the gyro's reading is also
// taken as its bias (the rover is not turning), which the paper does not do.
#pragma once

#include "itmnav/core/rover_interface.h"

namespace itmnav::estimation {

struct OdometryOptions {
  double track_m = 0.40;        ///< effective track width, for encoder-only yaw
  bool use_gyro = true;         ///< attitude from the gyros (else yaw from the encoders, roll/pitch held)
  bool level_at_rest = true;    ///< roll and pitch from the accelerometers at rest
  bool compass_at_rest = true;  ///< yaw from the compass at rest
  bool gyro_bias_at_rest = true;
};

class Odometry {
 public:
  /// Starts at `initial` (body frame in the world), with `first` as the previous reading.
  Odometry(const Pose& initial, const ProprioceptiveReading& first, const OdometryOptions& options = {});
  void update(const ProprioceptiveReading& reading);
  Pose pose() const { return pose_; }
  double distance() const { return distance_; }  ///< along the encoders, metres
  /// Roll, pitch, yaw of the estimate (Z-Y-X), radians.
  Vector rollPitchYaw() const;

 private:
  OdometryOptions options_;
  Pose pose_;
  ProprioceptiveReading last_;
  Vector gyro_bias_ = Vector::Zero();
  double distance_ = 0;
};

}  // namespace itmnav::estimation
