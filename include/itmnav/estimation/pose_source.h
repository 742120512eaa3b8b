// Where the executive takes its pose from. Odometry is one source; a later correction (scan
// matching against the Atlas, an operator's fix) replaces the estimate through `correct()`,
// and the source carries on from the corrected pose.
#pragma once

#include "itmnav/core/rover_interface.h"
#include "itmnav/core/se3.h"

namespace itmnav::estimation {

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  /// Takes the next proprioceptive reading.
  virtual void update(const ProprioceptiveReading& reading) = 0;
  /// The current estimate: body frame in the world, covariance in the body frame (core/se3.h).
  virtual PoseWithCovariance estimate() const = 0;
  /// Distance driven so far along the wheels, metres.
  virtual double distance() const = 0;
  /// Replaces the estimate (pose and covariance); later updates continue from it.
  virtual void correct(const PoseWithCovariance& corrected) = 0;

  Pose pose() const { return estimate().pose; }
};

}  // namespace itmnav::estimation
