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
/// Wraps an angle to [0, 2*pi).
double wrapTwoPi(double angle);
/// Wraps an angle to (-pi, pi].
double wrapPi(double angle);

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
