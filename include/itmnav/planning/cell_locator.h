// Point location on an ITM seen from above: which cell lies under (x, y), and the cells whose
// centroid lies near a point. A uniform grid of triangle bounding boxes in the xy-plane.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "itmnav/terrain/itm.h"

namespace itmnav::planning {

/// The point of cell `cell`'s plane above or below (x, y); the centroid's height for a vertical cell.
Point pointOnCell(const terrain::Itm& itm, int cell, double x, double y);

class CellLocator {
 public:
  explicit CellLocator(const terrain::Itm& itm);

  /// The cell whose xy-projection contains (x, y). Where several do (overhangs, steep faces),
  /// the one nearest in height to `z` when given, else the highest. -1 when none.
  int locate(double x, double y, std::optional<double> z = std::nullopt) const;

  /// Cells whose centroid lies within `radius` (xy distance) of (x, y), nearest first.
  std::vector<int> cellsNear(double x, double y, double radius) const;

  /// The cell with the nearest centroid (xy) within `radius` that `accept` takes, and its
  /// distance; {-1, infinity} when none. Bins are visited ring by ring, nearest first.
  std::pair<int, double> nearestCell(double x, double y, double radius, const std::function<bool(int)>& accept) const;

 private:
  template <class F>
  void forBins(double x0, double y0, double x1, double y1, F&& f) const;
  const terrain::Itm& itm_;
  double x0_ = 0, y0_ = 0, bin_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_, items_;  // CSR: bin -> triangles overlapping it
};

}  // namespace itmnav::planning
