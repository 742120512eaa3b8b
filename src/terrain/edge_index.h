// Internal to decimation: the original mesh's edges binned in the (azimuth, elevation) plane.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "itmnav/core/geometry.h"
#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain::detail {

/// The original mesh's edges binned in the (azimuth, elevation) plane, so the original edges
/// crossing a new edge can be listed exactly (grid traversal along the new edge).
class EdgeIndex {
 public:
  EdgeIndex(const PolarMesh& m, const std::vector<std::pair<int, int>>& edges) {
    std::vector<double> lengths;
    el_min_ = 1e9;
    double el_max = -1e9;
    for (std::size_t v = 0; v < m.vertexCount(); ++v) el_min_ = std::min(el_min_, m.elevation[v]), el_max = std::max(el_max, m.elevation[v]);
    for (const auto& [a, b] : edges) {
      const Eigen::Vector2d d(wrapPi(m.azimuth[b] - m.azimuth[a]), m.elevation[b] - m.elevation[a]);
      lengths.push_back(d.norm());
    }
    std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
    cell_ = std::max(2 * lengths[lengths.size() / 2], 1e-5);
    nx_ = std::max(1, static_cast<int>(std::ceil(2 * M_PI / cell_)));
    cell_x_ = 2 * M_PI / nx_;
    ny_ = std::max(1, static_cast<int>(std::ceil((el_max - el_min_) / cell_)) + 1);
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<int> fill;
      if (pass == 1) {
        for (std::size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
        ids_.resize(start_.back());
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (std::size_t e = 0; e < edges.size(); ++e) {
        const auto [a, b] = edges[e];
        const double ax = m.azimuth[a], bx = ax + wrapPi(m.azimuth[b] - ax);
        const int x0 = ix(std::min(ax, bx)), x1 = ix(std::max(ax, bx));
        const int y0 = iy(std::min(m.elevation[a], m.elevation[b])), y1 = iy(std::max(m.elevation[a], m.elevation[b]));
        for (int x = x0; x <= x1; ++x) {
          for (int y = y0; y <= y1; ++y) {
            const std::size_t bin = bin_of(x, y);
            if (pass == 0) ++start_[bin + 1];
            else ids_[fill[bin]++] = static_cast<int>(e);
          }
        }
      }
    }
    stamp_.assign(edges.size(), 0);
  }

  /// Calls f(edge id) once for every original edge binned along the segment p -> q
  /// (parameter coordinates, q's azimuth unwrapped relative to p's).
  template <class F>
  void alongSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& q, F&& f) {
    ++generation_;
    // Amanatides-Woo traversal of the bins the segment passes through.
    const Eigen::Vector2d d = q - p;
    int x = ix(p.x()), y = iy(p.y());
    const int x_end = ix(q.x()), y_end = iy(q.y());
    const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    auto boundary = [&](double origin, double dir, int i, int step, double size, double offset) {
      if (dir == 0) return inf;
      const double edge = offset + (step > 0 ? i + 1 : i) * size;
      return (edge - origin) / dir;
    };
    double tx = boundary(p.x(), d.x(), x, sx, cell_x_, 0.0), ty = boundary(p.y(), d.y(), y, sy, cell_, el_min_);
    const double dtx = d.x() == 0 ? inf : cell_x_ / std::abs(d.x()), dty = d.y() == 0 ? inf : cell_ / std::abs(d.y());
    for (int guard = 0; guard < 1000000; ++guard) {
      if (y >= 0 && y < ny_) {
        const std::size_t bin = bin_of(x, y);
        for (int k = start_[bin]; k < start_[bin + 1]; ++k) {
          const int e = ids_[k];
          if (stamp_[e] == generation_) continue;
          stamp_[e] = generation_;
          f(e);
        }
      }
      if (x == x_end && y == y_end) break;
      if (tx < ty) {
        if (tx > 1) break;
        tx += dtx;
        x += sx;
      } else {
        if (ty > 1) break;
        ty += dty;
        y += sy;
      }
    }
  }

 private:
  int ix(double az) const { return static_cast<int>(std::floor(az / cell_x_)); }
  int iy(double el) const { return static_cast<int>(std::floor((el - el_min_) / cell_)); }
  std::size_t bin_of(int x, int y) const {
    const int xm = ((x % nx_) + nx_) % nx_;
    return static_cast<std::size_t>(std::clamp(y, 0, ny_ - 1)) * nx_ + xm;
  }
  double cell_ = 1, cell_x_ = 1, el_min_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_, ids_;
  std::vector<unsigned> stamp_;
  unsigned generation_ = 0;
};

}  // namespace itmnav::terrain::detail
