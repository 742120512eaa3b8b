#include "itmnav/core/geometry.h"

#include <algorithm>
#include <cmath>

namespace itmnav {

Vector polarDirection(double azimuth, double elevation) {
  const double c = std::cos(elevation);
  return {c * std::cos(azimuth), c * std::sin(azimuth), std::sin(elevation)};
}

Point polarToCartesian(const PolarSample& sample) {
  return sample.range * polarDirection(sample.azimuth, sample.elevation);
}

PolarSample cartesianToPolar(const Point& p) {
  PolarSample s;
  s.range = p.norm();
  s.azimuth = wrapTwoPi(std::atan2(p.y(), p.x()));
  s.elevation = s.range > 0 ? std::asin(std::clamp(p.z() / s.range, -1.0, 1.0)) : 0.0;
  return s;
}

double detail::wrapTwoPiByFmod(double angle) {
  double a = std::fmod(angle, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  if (a >= 2 * M_PI) a = 0;  // fmod of a tiny negative value can round up to 2*pi
  return a;
}

Bounds meshBounds(const TriangleMesh& mesh) {
  Bounds b;
  for (const auto& v : mesh.vertices) b.add(v);
  return b;
}

Bounds scanBounds(const PolarScan& scan) {
  Bounds b;
  for (const auto& s : scan.samples) b.add(scan.sensor_pose * polarToCartesian(s));
  return b;
}

Vector rollPitchYaw(const Eigen::Matrix3d& r) {
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)), std::atan2(r(1, 0), r(0, 0))};
}

TriangleMesh transformed(const TriangleMesh& mesh, const Pose& pose) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = pose * v;
  return out;
}

Pose makePose(const Point& translation, double yaw, double pitch, double roll) {
  Pose pose = Pose::Identity();
  pose.linear() = (Eigen::AngleAxisd(yaw, Vector::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Vector::UnitY()) *
                   Eigen::AngleAxisd(roll, Vector::UnitX()))
                      .toRotationMatrix();
  pose.translation() = translation;
  return pose;
}

}  // namespace itmnav
