// Eq. 2 and Eq. 9 fast: the ITM binned on a square xy-grid once, each footprint then summed
// over the bins of a digital disk instead of walking thousands of cells. Near a sick360's mast
// a 0.4 m footprint of the full-resolution ITM holds ~6,000 vertices; walking them cost
// ~90 us per cell, summing ~200 bins costs a few.
//
// What changes against the exact definition (computeFootprint): the footprint is the bins
// whose centre lies within r of the centre of the bin holding x_j; n-bar sums the consistently
// oriented area vectors of the cells whose centroid falls in those bins; delta is an upper
// bound of Eq. 9 over the vertices in those bins, from each bin's vertex height range and its
// corners, too high by at most bin * sin(tilt) (0.9 cm at 10 degrees of tilt for the 5 cm bins of a 0.4 m footprint):
// conservative, never optimistic.
#pragma once

#include <unordered_map>
#include <vector>

#include "itmnav/planning/cost_models.h"

namespace itmnav::planning {

class FootprintGrid {
 public:
  /// Bin size radius / 8, grown so the grid never holds more than `max_bins`.
  FootprintGrid(const terrain::Itm& itm, double radius, std::size_t max_bins = std::size_t(4) << 20);
  /// Footprint terms for the footprint centred on cell j. Cells whose centroids share a bin
  /// share the disk, so its sums are kept per bin and only the offset of x_j is per cell.
  FootprintTerms terms(int cell);
  double binSize() const { return bin_; }

 private:
  int binOf(double x, double y) const;
  const terrain::Itm& itm_;
  double radius_, bin_ = 1, x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> area_x_, area_y_, area_z_, zmin_, zmax_;
  struct Row {
    int dj, half;  ///< the digital disk's row dj spans columns -half..half
  };
  std::vector<Row> rows_;
  const float* prefixRow(int j);
  std::vector<std::vector<float>> prefix_;  ///< per row, running sums of the area vectors (x, y, z interleaved)
  std::vector<char> occupied_;   ///< the bin holds a vertex
  struct DiskSums {
    Vector normal;
    double hi, lo;  ///< bounds of normal . (p - (bin low corner, z = 0)) over the disk's vertices
    int bins;
  };
  std::unordered_map<int, DiskSums> disks_;
};

}  // namespace itmnav::planning
