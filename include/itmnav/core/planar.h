// Helpers in the xy-plane (the ground seen from above), shared by planning and navigation.
#pragma once

#include <algorithm>
#include <cmath>

#include "itmnav/core/types.h"

namespace itmnav {

/// z of (b - a) x (c - a): positive when c lies left of a -> b.
inline double cross2(const Point& a, const Point& b, const Point& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// Distance between a and b seen from above.
/// (sqrt, not hypot: metre-scale coordinates cannot overflow, and hypot cost 4 % of a plan.)
inline double xyDistance(const Point& a, const Point& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y();
  return std::sqrt(dx * dx + dy * dy);
}

/// xy distance from p to the segment ab.
inline double pointSegmentXy(const Point& p, const Point& a, const Point& b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((p.x() - a.x()) * dx + (p.y() - a.y()) * dy) / len2, 0.0, 1.0) : 0.0;
  const double ex = p.x() - a.x() - t * dx, ey = p.y() - a.y() - t * dy;
  return std::sqrt(ex * ex + ey * ey);
}

}  // namespace itmnav
