// Internal to terrain: the half-edge conventions the decimator and the segment walk share.
// Half-edge 3t + k runs from corner k to corner k + 1 of triangle t. (The Delaunay triangulator
// shares kNone and numbers its own half-edges 4t + k: delaunay_2d.cpp.)
#pragma once

#include <Eigen/Core>

namespace itmnav::terrain::detail {

constexpr int kNone = -1;

/// The next and the previous half-edge of the same triangle.
inline int nextHalf(int h) { return h % 3 == 2 ? h - 2 : h + 1; }
inline int prevHalf(int h) { return h % 3 == 0 ? h + 2 : h - 1; }

/// Twice the signed area of (a, b, c) in the plane: > 0 counter-clockwise.
inline double orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

}  // namespace itmnav::terrain::detail
