// Recovering the grid of a scan taken on fixed angular steps but exported as a point list (most
// terrestrial scanners, and any organized frame whose row/col columns were dropped): the
// elevations fall into rows separated by gaps far wider than their spread, and along each row the
// azimuths advance by whole multiples of one step (a row may be offset by a fraction of a step,
// as staggered beams are). Internal to terrain (polar_triangulation.cpp).
#pragma once

#include <string>
#include <vector>

namespace itmnav::terrain {

struct RecoveredGrid {
  int rows = 0, cols = 0;
  std::vector<int> row, col;  ///< per direction
  double azimuth_step = 0;    ///< radians
  double row_spread = 0;      ///< the widest elevation spread within a row, radians
  double min_row_gap = 0;     ///< the narrowest gap between rows, radians
  bool full_turn = false;
};

/// `azimuth` in [0, 2 pi), one entry per distinct direction. False, saying why in `why`, when
/// the directions do not lie on such a grid.
bool recoverGrid(const std::vector<double>& azimuth, const std::vector<double>& elevation, RecoveredGrid& grid, std::string& why);

}  // namespace itmnav::terrain
