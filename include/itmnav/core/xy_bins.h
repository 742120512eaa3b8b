// Uniform square bins over the xy-plane, and items (cells, edges) listed under the bins their
// xy bounding boxes overlap. The one bin index the planner's point location, its clearance
// queries, the footprint grid and the detour's spacing all use.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav {

struct XyGrid {
  double x0 = 0, y0 = 0, bin = 1;  ///< the lower-left corner of bin (0, 0), the bin size
  int nx = 0, ny = 0;

  /// Bins of size `bin` from box.min, enough to hold box.max: ceil(extent / bin) + 1 per axis.
  static XyGrid covering(const Bounds& box, double bin) {
    XyGrid g;
    g.bin = bin;
    g.x0 = box.min.x();
    g.y0 = box.min.y();
    g.nx = std::max(1, static_cast<int>(std::ceil((box.max.x() - g.x0) / bin)) + 1);
    g.ny = std::max(1, static_cast<int>(std::ceil((box.max.y() - g.y0) / bin)) + 1);
    return g;
  }

  /// The column and row holding x and y (not clamped: may lie outside the grid).
  int column(double x) const { return static_cast<int>(std::floor((x - x0) / bin)); }
  int row(double y) const { return static_cast<int>(std::floor((y - y0) / bin)); }
  int clampColumn(int i) const { return std::clamp(i, 0, nx - 1); }
  int clampRow(int j) const { return std::clamp(j, 0, ny - 1); }
  bool contains(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny; }
  int index(int i, int j) const { return j * nx + i; }
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  /// The bin holding (x, y), clamped into the grid.
  int clampedIndex(double x, double y) const { return index(clampColumn(column(x)), clampRow(row(y))); }

  /// f(i, j) for each bin of the grid at Chebyshev distance k from (ci, cj), row by row; stops
  /// early (returning false) when f returns false. Bins of ring k lie at least (k - 1) bins
  /// from any point of bin (ci, cj).
  template <class F>
  bool forRing(int ci, int cj, int k, F&& f) const {
    for (int j = cj - k; j <= cj + k; ++j) {
      if (j < 0 || j >= ny) continue;
      const int step = (j == cj - k || j == cj + k) ? 1 : 2 * k;
      for (int i = ci - k; i <= ci + k; i += step)
        if (i >= 0 && i < nx && !f(i, j)) return false;
    }
    return true;
  }

  /// f(i, j) for each bin overlapping [xa, xb] x [ya, yb], clamped into the grid.
  template <class F>
  void forRange(double xa, double ya, double xb, double yb, F&& f) const {
    const int i0 = clampColumn(column(xa)), i1 = clampColumn(column(xb));
    const int j0 = clampRow(row(ya)), j1 = clampRow(row(yb));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) f(i, j);
  }
};

/// Items 0..count-1 listed under each bin their xy bounding box overlaps (CSR).
class XyBinIndex {
 public:
  XyBinIndex() = default;
  /// `box_of(k)` is item k's bounding box (only x and y are read).
  template <class BoxOf>
  XyBinIndex(const XyGrid& grid, std::size_t count, BoxOf&& box_of) : grid_(grid) {
    std::vector<int> fill(grid.size() + 1, 0);
    auto each = [&](auto&& f) {
      for (std::size_t k = 0; k < count; ++k) {
        const Bounds b = box_of(k);
        grid.forRange(b.min.x(), b.min.y(), b.max.x(), b.max.y(), [&](int i, int j) { f(grid.index(i, j), static_cast<int>(k)); });
      }
    };
    each([&](int bin, int) { ++fill[bin + 1]; });
    for (std::size_t i = 1; i < fill.size(); ++i) fill[i] += fill[i - 1];
    start_ = fill;
    items_.resize(static_cast<std::size_t>(fill.back()));
    each([&](int bin, int k) { items_[static_cast<std::size_t>(fill[bin]++)] = k; });
  }

  const XyGrid& grid() const { return grid_; }
  bool empty() const { return items_.empty(); }
  /// The items under bin `bin` (an index of the grid).
  const int* begin(int bin) const { return items_.data() + start_[static_cast<std::size_t>(bin)]; }
  const int* end(int bin) const { return items_.data() + start_[static_cast<std::size_t>(bin) + 1]; }

 private:
  XyGrid grid_;
  std::vector<int> start_, items_;
};

/// Which bins of a grid are taken: one flag per bin, for keeping one candidate per bin.
class XyBinSet {
 public:
  explicit XyBinSet(const XyGrid& grid) : grid_(grid), taken_(grid.size(), 0) {}
  /// Whether p's bin is taken; points outside the grid count as taken.
  bool contains(const Point& p) const {
    const int i = grid_.column(p.x()), j = grid_.row(p.y());
    return !grid_.contains(i, j) || taken_[static_cast<std::size_t>(grid_.index(i, j))];
  }
  void insert(const Point& p) {
    const int i = grid_.column(p.x()), j = grid_.row(p.y());
    if (grid_.contains(i, j)) taken_[static_cast<std::size_t>(grid_.index(i, j))] = 1;
  }

 private:
  XyGrid grid_;
  std::vector<char> taken_;
};

}  // namespace itmnav
