// Small geometric helpers used across modules.
#pragma once

#include <cmath>

#include "itmnav/core/types.h"

namespace itmnav {

/// Radians per degree.
constexpr double kDegree = M_PI / 180;

/// Unit direction of (azimuth, elevation) in the sensor frame.
Vector polarDirection(double azimuth, double elevation);
/// Sensor-frame Cartesian point of a return.
Point polarToCartesian(const PolarSample& sample);
/// Polar coordinates of a sensor-frame point; azimuth wrapped to [0, 2*pi).
PolarSample cartesianToPolar(const Point& p);
namespace detail {
double wrapTwoPiByFmod(double angle);
}  // namespace detail

/// Wraps an angle to [0, 2*pi). Inline: the triangulations and the decimation call it per
/// triangle and per edge.
inline double wrapTwoPi(double angle) {
  if (angle >= 0 && angle < 2 * M_PI) return angle;  // the common case; fmod would return it unchanged
  // Within one turn either side (a difference of two azimuths) fmod is exact and these return
  // what it leads to: below, the angle itself plus 2 pi; above, the angle less 2 pi (exact:
  // Sterbenz). fmod was a tenth of a grid triangulation's time.
  if (angle < 0 && angle > -2 * M_PI) {
    const double a = angle + 2 * M_PI;
    return a >= 2 * M_PI ? 0 : a;
  }
  if (angle >= 2 * M_PI && angle < 4 * M_PI) return angle - 2 * M_PI;
  return detail::wrapTwoPiByFmod(angle);
}

/// Wraps an angle to (-pi, pi].
inline double wrapPi(double angle) {
  const double a = wrapTwoPi(angle);
  return a > M_PI ? a - 2 * M_PI : a;
}

Bounds meshBounds(const TriangleMesh& mesh);
/// A copy of `mesh` with its vertices moved by `pose` (attributes copied unchanged).
TriangleMesh transformed(const TriangleMesh& mesh, const Pose& pose);
/// Bounds of the scan's returns in the world frame.
Bounds scanBounds(const PolarScan& scan);

/// Pose from translation and yaw/pitch/roll (Z-Y-X intrinsic), radians.
Pose makePose(const Point& translation, double yaw, double pitch = 0, double roll = 0);
/// (roll, pitch, yaw) of a rotation, Z-Y-X as makePose builds it; radians.
Vector rollPitchYaw(const Eigen::Matrix3d& rotation);

}  // namespace itmnav
