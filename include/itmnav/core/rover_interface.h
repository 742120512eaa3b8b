// What the mission executive needs from a rover, and nothing more: take a scan, read the
// proprioceptive sensors, command the wheels, read the clock. The simulator implements it
// today; a real rover or a ROS node would tomorrow.
#pragma once

#include <optional>
#include <string>

#include "itmnav/core/types.h"

namespace itmnav {

/// Body frame: x forward, y left, z up, origin on the ground plane under the rover's centre.
struct ProprioceptiveReading {
  double time_s = 0;
  double left_m = 0, right_m = 0;    ///< cumulative wheel-encoder distances, left and right side
  Vector gyro = Vector::Zero();      ///< body angular rate, rad/s
  Vector accel = Vector::Zero();     ///< specific force in the body frame, m/s^2 (at rest: gravity up)
  std::optional<double> compass_yaw; ///< heading, radians CCW from +x; only valid at rest
  bool at_rest = false;              ///< wheels stopped long enough for the compass to settle
};

class RoverInterface {
 public:
  virtual ~RoverInterface() = default;
  /// A scan in the sensor frame, taken at rest. Its sensor_pose is not filled in (the rover
  /// does not know where it is); `sensorMount()` gives the sensor in the body frame.
  virtual PolarScan scan() = 0;
  virtual Pose sensorMount() const = 0;
  /// Commands forward speed (m/s) and turn rate (rad/s) for `dt_s` seconds, then returns.
  virtual void drive(double v, double omega, double dt_s) = 0;
  /// Stands still for `dt_s` seconds (sensors settle; the compass becomes valid).
  virtual void rest(double dt_s) = 0;
  virtual ProprioceptiveReading read() const = 0;
  /// Set when a safety monitor stopped the rover (collision, tip-over, stuck); the reason.
  virtual std::optional<std::string> halted() const = 0;
  virtual double trackWidth() const = 0;  ///< effective distance between left and right wheels, m
};

}  // namespace itmnav
