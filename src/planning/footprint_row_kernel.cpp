#include "footprint_row_kernel.h"

#include <algorithm>

namespace itmnav::planning {

void rowSums(const float* ax, const float* ay, const float* az, const float* zmax, const float* zmin, int n,
             float sums[4]) {
  float x = 0, y = 0, z = 0, count = 0;
  for (int i = 0; i < n; ++i) {
    x += ax[i];
    y += ay[i];
    z += az[i];
    count += zmax[i] >= zmin[i] ? 1.0f : 0.0f;
  }
  sums[0] = x;
  sums[1] = y;
  sums[2] = z;
  sums[3] = count;
}

void rowHeightBounds(const float* zmax, const float* zmin, const float* column, int n, float ux, float uz, float& hi,
                     float& lo) {
  float h = hi, l = lo;
  for (int i = 0; i < n; ++i) {
    const float planar = ux * column[i];
    h = std::max(h, uz * zmax[i] + planar);
    l = std::min(l, uz * zmin[i] + planar);
  }
  hi = h;
  lo = l;
}

}  // namespace itmnav::planning
