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
  const int reach = static_cast<int>(std::ceil(radius / bin_));
  for (int dj = -reach; dj <= reach; ++dj)
    for (int di = -reach; di <= reach; ++di)
      if (std::hypot(di, dj) * bin_ <= radius) disk_.emplace_back(di, dj);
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
    // Pass 1, Eq. 2: the summed area vectors.
    double sx = 0, sy = 0, sz = 0;
    int bins = 0;
    for (const auto& [di, dj] : disk_) {
      const int i = i0 + di, j = j0 + dj;
      if (i < 0 || j < 0 || i >= nx_ || j >= ny_) continue;
      const std::size_t k = std::size_t(j) * nx_ + i;
      sx += area_x_[k];
      sy += area_y_[k];
      sz += area_z_[k];
      bins += zmax_[k] >= zmin_[k];
    }
    Vector n(sx, sy, sz);
    if (n.dot(itm_.up) < 0) n = -n;
    DiskSums d{n.norm() > 0 ? Vector(n.normalized()) : itm_.normal[cell], -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity(), bins};
    // Pass 2, Eq. 9 bounded per bin: n.(p - ref) over a bin's vertices lies between the values
    // at its lowest/highest vertex height combined with its nearest/farthest corner.
    const Vector& u = d.normal;
    const double span = (std::abs(u.x()) + std::abs(u.y())) * bin_;
    for (const auto& [di, dj] : disk_) {
      const int i = i0 + di, j = j0 + dj;
      if (i < 0 || j < 0 || i >= nx_ || j >= ny_) continue;
      const std::size_t k = std::size_t(j) * nx_ + i;
      if (!(zmax_[k] >= zmin_[k])) continue;
      const double planar_lo = (u.x() * di + u.y() * dj) * bin_ + std::min(0.0, u.x() * bin_) + std::min(0.0, u.y() * bin_);
      d.hi = std::max(d.hi, u.z() * zmax_[k] + planar_lo + span);
      d.lo = std::min(d.lo, u.z() * zmin_[k] + planar_lo);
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
