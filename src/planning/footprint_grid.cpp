#include "itmnav/planning/footprint_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "footprint_row_kernel.h"

namespace itmnav::planning {

FootprintGrid::FootprintGrid(const terrain::Itm& itm, double radius, std::size_t max_bins) : itm_(itm) {
  Bounds box;
  for (const Point& p : itm.mesh.vertices) box.add(p);
  if (box.empty()) return;
  const double w = box.max.x() - box.min.x(), h = box.max.y() - box.min.y();
  grid_ = XyGrid::covering(box, std::max(radius / 8, std::sqrt(std::max(w * h, 1e-12) / double(max_bins))));
  const double bin = grid_.bin;
  const std::size_t n = grid_.size();
  area_x_.assign(n, 0);
  area_y_.assign(n, 0);
  area_z_.assign(n, 0);
  // Heights relative to the lowest vertex (float keeps sub-millimetre steps even on a DEM at
  // -4,000 m); empty bins hold finite sentinels far outside any height, so the row kernel
  // needs no test for them.
  z0_ = box.min.z();
  zmin_.assign(n, kNoMin);
  zmax_.assign(n, kNoMax);
  for (const auto& t : itm.mesh.triangles) {
    const Point &a = itm.mesh.vertices[t[0]], &b = itm.mesh.vertices[t[1]], &c = itm.mesh.vertices[t[2]];
    const Point centroid = (a + b + c) / 3;
    const Vector av = 0.5 * (b - a).cross(c - a);
    const int k = grid_.clampedIndex(centroid.x(), centroid.y());
    area_x_[k] += static_cast<float>(av.x());
    area_y_[k] += static_cast<float>(av.y());
    area_z_[k] += static_cast<float>(av.z());
  }
  for (const Point& p : itm.mesh.vertices) {  // the sentinels give way to the first vertex
    const int k = grid_.clampedIndex(p.x(), p.y());
    const auto z = static_cast<float>(p.z() - z0_);
    zmin_[k] = std::min(zmin_[k], z);
    zmax_[k] = std::max(zmax_[k], z);
  }
  // The digital disk as one span of columns per row.
  const int reach = static_cast<int>(std::ceil(radius / bin));
  for (int dj = -reach; dj <= reach; ++dj) {
    int w = -1;
    for (int di = 0; di <= reach; ++di)
      if (std::hypot(di, dj) * bin <= radius) w = di;
    if (w >= 0) rows_.push_back({dj, w});
  }
  // The planar offset of column di from the disk's centre column, as the row kernel reads it.
  for (int di = -reach; di <= reach; ++di) column_offset_.push_back(static_cast<float>(di * bin));
  // Float rounding in the kernel, bounded from above and added so delta stays an upper bound.
  rounding_ = 8 * std::numeric_limits<float>::epsilon() * ((box.max.z() - box.min.z()) + 2 * (reach + 1) * bin);
}

namespace {
std::size_t slotOf(int bin, std::size_t mask) { return (static_cast<std::size_t>(bin) * 0x9E3779B97F4A7C15ull >> 20) & mask; }
}  // namespace

const FootprintGrid::DiskSums* FootprintGrid::findDisk(int bin) const {
  if (slot_bin_.empty()) return nullptr;
  const std::size_t mask = slot_bin_.size() - 1;
  for (std::size_t s = slotOf(bin, mask);; s = (s + 1) & mask) {
    if (slot_bin_[s] == bin) return &disks_[slot_disk_[s]];
    if (slot_bin_[s] < 0) return nullptr;
  }
}

void FootprintGrid::addDisk(int bin, const DiskSums& disk) {
  disks_.push_back(disk);
  disk_bin_.push_back(bin);
  if (2 * disks_.size() > slot_bin_.size()) {  // rebuilt at half full, to a quarter
    std::size_t size = 1024;
    while (size < 4 * disks_.size()) size *= 2;
    slot_bin_.assign(size, -1);
    slot_disk_.assign(slot_bin_.size(), -1);
    for (std::size_t i = 0; i + 1 < disks_.size(); ++i) addSlot(disk_bin_[i], static_cast<int>(i));
  }
  addSlot(bin, static_cast<int>(disks_.size() - 1));
}

void FootprintGrid::addSlot(int bin, int disk) {
  const std::size_t mask = slot_bin_.size() - 1;
  std::size_t s = slotOf(bin, mask);
  while (slot_bin_[s] >= 0) s = (s + 1) & mask;
  slot_bin_[s] = bin;
  slot_disk_[s] = disk;
}

FootprintTerms FootprintGrid::terms(int cell) {
  const Point& xj = itm_.centroid[cell];
  const int k0 = grid_.clampedIndex(xj.x(), xj.y());
  const int nx = grid_.nx, ny = grid_.ny;
  const double bin = grid_.bin;
  const int i0 = k0 % nx, j0 = k0 / nx;
  const Point ref(grid_.x0 + i0 * bin, grid_.y0 + j0 * bin, z0_);
  const DiskSums* found = findDisk(k0);
  if (!found) {
    // Pass 1, Eq. 2: the summed area vectors, and the count of bins holding a vertex.
    double sx = 0, sy = 0, sz = 0, bins = 0;
    for (const Row& row : rows_) {
      const int j = j0 + row.dj;
      if (j < 0 || j >= ny) continue;
      const int ia = std::max(0, i0 - row.half), ib = std::min(nx - 1, i0 + row.half);
      if (ia > ib) continue;
      const std::size_t k = std::size_t(j) * nx + ia;
      float sums[4];
      rowSums(&area_x_[k], &area_y_[k], &area_z_[k], &zmax_[k], &zmin_[k], ib - ia + 1, sums);
      sx += sums[0];
      sy += sums[1];
      sz += sums[2];
      bins += sums[3];
    }
    Vector n(sx, sy, sz);
    if (n.dot(itm_.up) < 0) n = -n;
    DiskSums d{n.norm() > 0 ? Vector(n.normalized()) : itm_.normal[cell], -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity(), static_cast<int>(bins)};
    // Pass 2, Eq. 9 bounded per bin: n.(p - ref) over a bin's vertices lies between the values
    // at its lowest/highest vertex height combined with its nearest/farthest corner.
    const Vector& u = d.normal;
    const double span = (std::abs(u.x()) + std::abs(u.y())) * bin;
    const double corner = std::min(0.0, u.x() * bin) + std::min(0.0, u.y() * bin);
    const int reach = static_cast<int>(column_offset_.size() / 2);
    for (const Row& row : rows_) {
      const int j = j0 + row.dj;
      if (j < 0 || j >= ny) continue;
      const int ia = std::max(0, i0 - row.half), ib = std::min(nx - 1, i0 + row.half);
      if (ia > ib) continue;
      const std::size_t base = std::size_t(j) * nx;
      const double row_term = u.y() * row.dj * bin + corner;
      float hi = kNoMax, lo = kNoMin;
      if (u.z() > kMinUp) {
        rowHeightBounds(&zmax_[base + ia], &zmin_[base + ia], &column_offset_[ia - i0 + reach], ib - ia + 1,
                        static_cast<float>(u.x()), static_cast<float>(u.z()), hi, lo);
      } else {  // a near-vertical mean normal: heights barely count, the sentinels would
        for (int i = ia; i <= ib; ++i) {
          if (zmax_[base + i] < zmin_[base + i]) continue;
          const float planar = static_cast<float>(u.x()) * column_offset_[i - i0 + reach];
          hi = std::max(hi, static_cast<float>(u.z()) * zmax_[base + i] + planar);
          lo = std::min(lo, static_cast<float>(u.z()) * zmin_[base + i] + planar);
        }
      }
      if (hi > -kSeen) d.hi = std::max(d.hi, hi + row_term + span + rounding_);
      if (lo < kSeen) d.lo = std::min(d.lo, lo + row_term - rounding_);
    }
    addDisk(k0, d);
    found = &disks_.back();
  }
  const DiskSums& d = *found;
  FootprintTerms f;
  f.mean_normal = d.normal;
  f.cells = d.bins;
  const double offset = d.normal.dot(xj - ref);
  f.roughness_m = std::max({0.0, d.hi - offset, offset - d.lo});
  return f;
}

}  // namespace itmnav::planning
