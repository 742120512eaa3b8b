#include "itmnav/planning/footprint_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace itmnav::planning {

FootprintGrid::FootprintGrid(const terrain::Itm& itm, double radius, std::size_t max_bins) : itm_(itm), radius_(radius) {
  Bounds box;
  for (const Point& p : itm.mesh.vertices) box.add(p);
  if (box.empty()) return;
  const double w = box.max.x() - box.min.x(), h = box.max.y() - box.min.y();
  bin_ = std::max(radius / 8, std::sqrt(std::max(w * h, 1e-12) / double(max_bins)));
  x0_ = box.min.x();
  y0_ = box.min.y();
  nx_ = static_cast<int>(w / bin_) + 1;
  ny_ = static_cast<int>(h / bin_) + 1;
  const std::size_t n = std::size_t(nx_) * ny_;
  area_x_.assign(n, 0);
  area_y_.assign(n, 0);
  area_z_.assign(n, 0);
  zmin_.assign(n, std::numeric_limits<float>::infinity());
  zmax_.assign(n, -std::numeric_limits<float>::infinity());
  for (const auto& t : itm.mesh.triangles) {
    const Point &a = itm.mesh.vertices[t[0]], &b = itm.mesh.vertices[t[1]], &c = itm.mesh.vertices[t[2]];
    const Point centroid = (a + b + c) / 3;
    const Vector av = 0.5 * (b - a).cross(c - a);
    const int k = binOf(centroid.x(), centroid.y());
    area_x_[k] += static_cast<float>(av.x());
    area_y_[k] += static_cast<float>(av.y());
    area_z_[k] += static_cast<float>(av.z());
  }
  for (const Point& p : itm.mesh.vertices) {
    const int k = binOf(p.x(), p.y());
    zmin_[k] = std::min(zmin_[k], static_cast<float>(p.z()));
    zmax_[k] = std::max(zmax_[k], static_cast<float>(p.z()));
  }
  // The digital disk as one span of columns per row.
  const int reach = static_cast<int>(std::ceil(radius / bin_));
  for (int dj = -reach; dj <= reach; ++dj) {
    int w = -1;
    for (int di = 0; di <= reach; ++di)
      if (std::hypot(di, dj) * bin_ <= radius) w = di;
    if (w >= 0) rows_.push_back({dj, w});
  }
  // Row prefix sums of the area vectors, made when a footprint first needs the row: a disk's
  // Eq. 2 sum is then two look-ups per row.
  prefix_.resize(ny_);
  occupied_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) occupied_[k] = zmax_[k] >= zmin_[k];
}

const float* FootprintGrid::prefixRow(int j) {
  std::vector<float>& row = prefix_[j];
  if (row.empty()) {
    row.assign(3 * std::size_t(nx_ + 1), 0);
    float* p = row.data();
    for (int i = 0; i < nx_; ++i) {
      const std::size_t k = std::size_t(j) * nx_ + i;
      p[3 * i + 3] = p[3 * i] + area_x_[k];
      p[3 * i + 4] = p[3 * i + 1] + area_y_[k];
      p[3 * i + 5] = p[3 * i + 2] + area_z_[k];
    }
  }
  return row.data();
}

int FootprintGrid::binOf(double x, double y) const {
  const int i = std::clamp(static_cast<int>((x - x0_) / bin_), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>((y - y0_) / bin_), 0, ny_ - 1);
  return j * nx_ + i;
}

FootprintTerms FootprintGrid::terms(int cell) {
  const Point& xj = itm_.centroid[cell];
  const int k0 = binOf(xj.x(), xj.y());
  const int i0 = k0 % nx_, j0 = k0 / nx_;
  const Point ref(x0_ + i0 * bin_, y0_ + j0 * bin_, 0);
  auto found = disks_.find(k0);
  if (found == disks_.end()) {
    // Pass 1, Eq. 2: the summed area vectors, and the count of bins holding a vertex.
    double sx = 0, sy = 0, sz = 0;
    int bins = 0;
    for (const Row& row : rows_) {
      const int j = j0 + row.dj;
      if (j < 0 || j >= ny_) continue;
      const int ia = std::max(0, i0 - row.half), ib = std::min(nx_ - 1, i0 + row.half);
      if (ia > ib) continue;
      const float* row_prefix = prefixRow(j);
      const float* pa = row_prefix + 3 * ia;
      const float* pb = row_prefix + 3 * (ib + 1);
      sx += pb[0] - pa[0];
      sy += pb[1] - pa[1];
      sz += pb[2] - pa[2];
      const char* occ = &occupied_[std::size_t(j) * nx_];
      for (int i = ia; i <= ib; ++i) bins += occ[i];
    }
    Vector n(sx, sy, sz);
    if (n.dot(itm_.up) < 0) n = -n;
    DiskSums d{n.norm() > 0 ? Vector(n.normalized()) : itm_.normal[cell], -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity(), bins};
    // Pass 2, Eq. 9 bounded per bin: n.(p - ref) over a bin's vertices lies between the values
    // at its lowest/highest vertex height combined with its nearest/farthest corner.
    const Vector& u = d.normal;
    const double span = (std::abs(u.x()) + std::abs(u.y())) * bin_;
    const double corner = std::min(0.0, u.x() * bin_) + std::min(0.0, u.y() * bin_);
    for (const Row& row : rows_) {
      const int j = j0 + row.dj;
      if (j < 0 || j >= ny_) continue;
      const int ia = std::max(0, i0 - row.half), ib = std::min(nx_ - 1, i0 + row.half);
      const std::size_t base = std::size_t(j) * nx_;
      const double row_term = u.y() * row.dj * bin_ + corner;
      for (int i = ia; i <= ib; ++i) {
        const std::size_t k = base + i;
        if (!occupied_[k]) continue;
        const double planar_lo = u.x() * (i - i0) * bin_ + row_term;
        d.hi = std::max(d.hi, u.z() * zmax_[k] + planar_lo + span);
        d.lo = std::min(d.lo, u.z() * zmin_[k] + planar_lo);
      }
    }
    found = disks_.emplace(k0, d).first;
  }
  const DiskSums& d = found->second;
  FootprintTerms f;
  f.mean_normal = d.normal;
  f.cells = d.bins;
  const double offset = d.normal.dot(xj - ref);
  f.roughness_m = std::max({0.0, d.hi - offset, offset - d.lo});
  return f;
}

}  // namespace itmnav::planning
