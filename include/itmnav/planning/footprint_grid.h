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

#include <vector>

#include "itmnav/core/xy_bins.h"
#include "itmnav/planning/cost_models.h"

namespace itmnav::planning {

class FootprintGrid {
 public:
  /// Bin size radius / 8, grown so the grid never holds more than `max_bins`.
  FootprintGrid(const terrain::Itm& itm, double radius, std::size_t max_bins = std::size_t(4) << 20);
  /// Footprint terms for the footprint centred on cell j. Cells whose centroids share a bin
  /// share the disk, so its sums are kept per bin and only the offset of x_j is per cell.
  FootprintTerms terms(int cell);
  double binSize() const { return grid_.bin; }

 private:
  const terrain::Itm& itm_;
  XyGrid grid_;
  std::vector<float> area_x_, area_y_, area_z_;
  std::vector<float> zmin_, zmax_;     ///< per bin, relative to z0_; kNoMin / kNoMax when empty (zmax < zmin)
  double z0_ = 0;                      ///< the lowest vertex height
  std::vector<float> column_offset_;   ///< di * bin for di = -reach..reach
  double rounding_ = 0;                ///< added to the bounds: the row kernel's float rounding
  static constexpr float kNoMax = -1e30f, kNoMin = 1e30f;  ///< an empty bin's zmax and zmin
  static constexpr float kSeen = 1e20f;  ///< |bounds| below this came from an occupied bin
  static constexpr double kMinUp = 1e-3;  ///< mean normals with less z take the guarded loop
  struct Row {
    int dj, half;  ///< the digital disk's row dj spans columns -half..half
  };
  std::vector<Row> rows_;
  struct DiskSums {
    Vector normal;
    double hi, lo;  ///< bounds of normal . (p - (bin low corner, z = 0)) over the disk's vertices
    int bins;
  };
  /// The disks computed so far, found by bin through an open-addressing table (a node-based
  /// map cost an allocation per disk, a fifth of a coarse ITM's footprint time).
  std::vector<DiskSums> disks_;
  std::vector<int> disk_bin_;              ///< the bin of each disk
  std::vector<int> slot_bin_, slot_disk_;  ///< power-of-two size; bin -1: empty
  const DiskSums* findDisk(int bin) const;
  void addDisk(int bin, const DiskSums& disk);
  void addSlot(int bin, int disk);
};

}  // namespace itmnav::planning
