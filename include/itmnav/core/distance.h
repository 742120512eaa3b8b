// Point-to-triangle and point-to-segment distances, shared by decimation and its verification.
#pragma once

#include <algorithm>

#include "itmnav/core/types.h"

namespace itmnav {

/// Closest point to p on triangle (a, b, c).
Point closestPointOnTriangle(const Point& p, const Point& a, const Point& b, const Point& c);

inline double pointTriangleDistance(const Point& p, const Point& a, const Point& b, const Point& c) {
  return (p - closestPointOnTriangle(p, a, b, c)).norm();
}

/// Distance from p to the segment (a, b) in 3D.
inline double pointSegmentDistance(const Point& p, const Point& a, const Point& b) {
  const Vector ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace itmnav
