// Point location on an ITM seen from above: which cell lies under (x, y), and the cells whose
// centroid lies near a point. Triangle bounding boxes in uniform xy bins (core/xy_bins.h).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "itmnav/core/xy_bins.h"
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
  const terrain::Itm& itm_;
  XyBinIndex index_;  ///< bin -> triangles whose xy box overlaps it
};

}  // namespace itmnav::planning
