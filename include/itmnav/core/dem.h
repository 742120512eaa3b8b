// A north-up regular elevation grid (digital elevation model).
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav {

/// Row 0 is the top (largest y) row; column 0 the left (smallest x). Cell (r, c) covers
/// x in [origin_x + c*cell_x, origin_x + (c+1)*cell_x] and y in
/// [origin_y - (r+1)*cell_y, origin_y - r*cell_y]; its value is the height at the cell centre.
/// Missing values (NODATA) are NaN.
struct Dem {
  int cols = 0, rows = 0;
  double origin_x = 0, origin_y = 0;  ///< world x, y of the top-left corner, metres
  double cell_x = 1, cell_y = 1;      ///< cell size, metres, both > 0
  std::vector<double> z;              ///< rows*cols heights, row-major, NaN = missing
  std::string projection_wkt;         ///< coordinate system as WKT, may be empty
  std::map<std::string, std::string> metadata;  ///< key=value items of the file (GDAL's default domain)

  double at(int r, int c) const { return z[static_cast<std::size_t>(r) * cols + c]; }
  double& at(int r, int c) { return z[static_cast<std::size_t>(r) * cols + c]; }
  bool missing(int r, int c) const { return std::isnan(at(r, c)); }
  double centerX(int c) const { return origin_x + (c + 0.5) * cell_x; }
  double centerY(int r) const { return origin_y - (r + 0.5) * cell_y; }
  double width() const { return cols * cell_x; }
  double height() const { return rows * cell_y; }
  /// Bilinear height between cell centres (clamped to the outer centres); NaN when a
  /// neighbouring value is missing or (x, y) is outside the grid.
  double heightAt(double x, double y) const;
};

}  // namespace itmnav
