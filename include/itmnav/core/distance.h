// Point-to-triangle distance, shared by decimation and its verification.
#pragma once

#include "itmnav/core/types.h"

namespace itmnav {

/// Closest point to p on triangle (a, b, c).
Point closestPointOnTriangle(const Point& p, const Point& a, const Point& b, const Point& c);

inline double pointTriangleDistance(const Point& p, const Point& a, const Point& b, const Point& c) {
  return (p - closestPointOnTriangle(p, a, b, c)).norm();
}

}  // namespace itmnav
