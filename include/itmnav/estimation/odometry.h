// 6-DOF odometry (paper §3.1): wheel encoders for distance, gyros for attitude (skid-steer
// slips in turns, so encoder yaw is poor), accelerometers resetting roll and pitch from
// gravity at rest, the compass resetting yaw at rest. At rest the gyro's reading is also
// taken as its bias (the rover is not turning), which the paper does not do.
//
// The estimate carries a covariance (core/se3.h: body frame, translation then rotation) that
// grows with the distance and the rotation driven, as random walks:
//   per step of d metres and a radians turned, the body-frame increment has variance
//   (sigma_along^2 d, sigma_lateral^2 d, sigma_vertical^2 d, sigma_tilt^2 d, sigma_tilt^2 d,
//    sigma_yaw_per_m^2 d + sigma_yaw_per_rad^2 a),
// and at rest roll and pitch (levelling) and yaw (compass) are reset to their sensors' noise,
// uncorrelated with the position. The default constants were measured on the simulated rover
// (sim::RoverSimOptions defaults) with `itmnav experiment odometry` (DESIGN.md, "Odometry
// covariance"); a real rover measures its own.
#pragma once

#include "itmnav/estimation/pose_source.h"

namespace itmnav::estimation {

struct OdometryNoise {
  double sigma_along = 0.045;        ///< m / sqrt(m): along-track (slip), random walk per metre
  double sigma_lateral = 0.017;      ///< m / sqrt(m)
  double sigma_vertical = 0.02;      ///< m / sqrt(m)
  double sigma_tilt = 0.007;         ///< rad / sqrt(m): roll and pitch while driving
  double sigma_yaw_per_m = 0.002;    ///< rad / sqrt(m)
  double sigma_yaw_per_rad = 0.01;   ///< rad / sqrt(rad turned)
  double level_sigma_rad = 0.0026;   ///< roll and pitch after levelling at rest
  double compass_sigma_rad = 0.0095;  ///< yaw after the compass at rest
  double initial_sigma_m = 0.0;      ///< the start pose's position uncertainty
  double initial_sigma_rad = 0.0;    ///< ... and attitude
};

struct OdometryOptions {
  double track_m = 0.40;        ///< effective track width, for encoder-only yaw
  bool use_gyro = true;         ///< attitude from the gyros (else yaw from the encoders, roll/pitch held)
  bool level_at_rest = true;    ///< roll and pitch from the accelerometers at rest
  bool compass_at_rest = true;  ///< yaw from the compass at rest
  bool gyro_bias_at_rest = true;
  OdometryNoise noise;
};

class Odometry : public PoseSource {
 public:
  /// Starts at `initial` (body frame in the world), with `first` as the previous reading.
  Odometry(const Pose& initial, const ProprioceptiveReading& first, const OdometryOptions& options = {});
  void update(const ProprioceptiveReading& reading) override;
  PoseWithCovariance estimate() const override { return {pose_, covariance_}; }
  double distance() const override { return distance_; }  ///< along the encoders, metres
  void correct(const PoseWithCovariance& corrected) override;
  /// Roll, pitch, yaw of the estimate (Z-Y-X), radians.
  Vector rollPitchYaw() const;

 private:
  void propagateCovariance(const Pose& increment, double distance, double turned);
  void resetAtRest(bool levelled, bool compass);
  OdometryOptions options_;
  Pose pose_;
  Matrix6 covariance_ = Matrix6::Zero();
  ProprioceptiveReading last_;
  Vector gyro_bias_ = Vector::Zero();
  double distance_ = 0;
};

}  // namespace itmnav::estimation
