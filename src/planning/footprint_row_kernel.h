// The inner loops of a binned footprint (Eq. 2 and Eq. 9) over one row of the disk's bins, in
// a file of their own: compiled with -ffinite-math-only -fno-signed-zeros -fassociative-math
// -fno-trapping-math (every input is finite, empty bins hold finite sentinels, and the sums
// may be taken in any order), so the compiler turns them into vector instructions.
#pragma once

namespace itmnav::planning {

/// sums = {sum ax, sum ay, sum az, number of occupied bins (zmax >= zmin)} over i = 0..n-1.
void rowSums(const float* ax, const float* ay, const float* az, const float* zmax, const float* zmin, int n,
             float sums[4]);

/// hi = max(hi, uz * zmax[i] + ux * column[i]), lo = min(lo, uz * zmin[i] + ux * column[i])
/// over i = 0..n-1.
void rowHeightBounds(const float* zmax, const float* zmin, const float* column, int n, float ux, float uz, float& hi,
                     float& lo);

}  // namespace itmnav::planning
