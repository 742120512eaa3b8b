#include "itmnav/planning/cell_locator.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <limits>

#include "itmnav/core/planar.h"

namespace itmnav::planning {
namespace {

/// Barycentric containment in the xy-plane, either orientation, with a small tolerance.
bool containsXy(const Point& a, const Point& b, const Point& c, double x, double y) {
  const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  if (std::abs(d) < 1e-14) return false;
  const double l1 = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / d;
  const double l2 = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / d;
  const double l3 = 1 - l1 - l2;
  const double eps = -1e-9;
  return l1 >= eps && l2 >= eps && l3 >= eps;
}

}  // namespace

Point pointOnCell(const terrain::Itm& itm, int cell, double x, double y) {
  const Point& a = itm.mesh.vertices[itm.mesh.triangles[cell][0]];
  const Vector& n = itm.normal[cell];
  const double z = std::abs(n.z()) > 1e-12 ? a.z() - (n.x() * (x - a.x()) + n.y() * (y - a.y())) / n.z() : itm.centroid[cell].z();
  return {x, y, z};
}

CellLocator::CellLocator(const terrain::Itm& itm) : itm_(itm) {
  Bounds box;
  double extent = 0;
  for (const auto& t : itm.mesh.triangles) {
    Bounds tb;
    for (int k = 0; k < 3; ++k) tb.add(itm.mesh.vertices[t[k]]);
    extent += std::max(tb.max.x() - tb.min.x(), tb.max.y() - tb.min.y());
    box.add(tb.min);
    box.add(tb.max);
  }
  const std::size_t n = itm.mesh.triangles.size();
  if (n == 0) return;
  // Bins about twice the mean triangle size, but never more than ~4 bins per triangle overall.
  const double area = std::max(1e-6, (box.max.x() - box.min.x()) * (box.max.y() - box.min.y()));
  bin_ = std::max({2 * extent / double(n), std::sqrt(area / (4.0 * double(n))), 1e-3});
  x0_ = box.min.x();
  y0_ = box.min.y();
  nx_ = std::max(1, static_cast<int>(std::ceil((box.max.x() - x0_) / bin_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil((box.max.y() - y0_) / bin_)) + 1);
  std::vector<int> count(std::size_t(nx_) * ny_ + 1, 0);
  auto each = [&](auto&& f) {
    for (std::size_t t = 0; t < n; ++t) {
      Bounds tb;
      for (int k = 0; k < 3; ++k) tb.add(itm.mesh.vertices[itm.mesh.triangles[t][k]]);
      forBins(tb.min.x(), tb.min.y(), tb.max.x(), tb.max.y(), [&](int b) { f(b, static_cast<int>(t)); });
    }
  };
  each([&](int b, int) { ++count[b + 1]; });
  for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  start_ = count;
  items_.resize(count.back());
  each([&](int b, int t) { items_[count[b]++] = t; });
}

template <class F>
void CellLocator::forBins(double xa, double ya, double xb, double yb, F&& f) const {
  const int i0 = std::clamp(static_cast<int>(std::floor((xa - x0_) / bin_)), 0, nx_ - 1);
  const int i1 = std::clamp(static_cast<int>(std::floor((xb - x0_) / bin_)), 0, nx_ - 1);
  const int j0 = std::clamp(static_cast<int>(std::floor((ya - y0_) / bin_)), 0, ny_ - 1);
  const int j1 = std::clamp(static_cast<int>(std::floor((yb - y0_) / bin_)), 0, ny_ - 1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) f(j * nx_ + i);
}

int CellLocator::locate(double x, double y, std::optional<double> z) const {
  if (items_.empty() || !std::isfinite(x) || !std::isfinite(y)) return -1;
  const double fx = (x - x0_) / bin_, fy = (y - y0_) / bin_;
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return -1;
  const int b = static_cast<int>(fy) * nx_ + static_cast<int>(fx);
  int best = -1;
  double best_score = std::numeric_limits<double>::infinity();
  for (int k = start_[b]; k < start_[b + 1]; ++k) {
    const int t = items_[k];
    const auto& tri = itm_.mesh.triangles[t];
    const Point &p = itm_.mesh.vertices[tri[0]], &q = itm_.mesh.vertices[tri[1]], &r = itm_.mesh.vertices[tri[2]];
    if (!containsXy(p, q, r, x, y)) continue;
    const double h = pointOnCell(itm_, t, x, y).z();
    const double score = (z && std::isfinite(*z)) ? std::abs(h - *z) : -h;
    if (score < best_score) {
      best_score = score;
      best = t;
    }
  }
  return best;
}

std::vector<int> CellLocator::cellsNear(double x, double y, double radius) const {
  std::vector<std::pair<double, int>> found;
  if (!items_.empty()) {
    forBins(x - radius, y - radius, x + radius, y + radius, [&](int b) {
      for (int k = start_[b]; k < start_[b + 1]; ++k) {
        const int t = items_[k];
        const double d = xyDistance(itm_.centroid[t], Point(x, y, 0));
        if (d <= radius) found.emplace_back(d, t);
      }
    });
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  std::vector<int> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

std::pair<int, double> CellLocator::nearestCell(double x, double y, double radius, const std::function<bool(int)>& accept) const {
  std::pair<int, double> best(-1, std::numeric_limits<double>::infinity());
  if (items_.empty()) return best;
  const int ci = static_cast<int>(std::floor((x - x0_) / bin_)), cj = static_cast<int>(std::floor((y - y0_) / bin_));
  const int rings = static_cast<int>(std::ceil(radius / bin_)) + 1;
  // A ring's candidates as 64-bit keys, the float distance's bits above the cell, put into
  // shells of distance by a counting pass, and each shell sorted only when the walk outwards
  // reaches it: on a coarse ITM thousands of blind-spot rim cells lie nearer than the first
  // good one, and sorting whole rings of (double, int) pairs was half the time of a snapped
  // start. Float rounding is monotone, so an exactly nearer cell never sorts later; cells of
  // equal key share a shell, are all asked, and the exactly nearest accepted one is kept.
  std::vector<std::uint64_t> ring, shelled;
  std::vector<int> shell_start;
  auto keyOf = [](double d, int t) {
    const float f = static_cast<float>(d);
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);  // non-negative floats order as their bits
    return (std::uint64_t(bits) << 32) | std::uint32_t(t);
  };
  auto distanceOf = [](std::uint64_t key) {
    const auto bits = static_cast<std::uint32_t>(key >> 32);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  };
  const Point at(x, y, 0);
  for (int k = 0; k <= rings; ++k) {
    // Bins of ring k are at least (k - 1) bins away from (x, y).
    if (best.first >= 0 && best.second <= (k - 1) * bin_) break;
    ring.clear();
    float nearest = std::numeric_limits<float>::infinity(), farthest = 0;
    for (int j = cj - k; j <= cj + k; ++j) {
      if (j < 0 || j >= ny_) continue;
      const bool edge_row = j == cj - k || j == cj + k;
      for (int i = ci - k; i <= ci + k; i += (edge_row || k == 0) ? 1 : 2 * k) {
        if (i < 0 || i >= nx_) continue;
        const int b = j * nx_ + i;
        for (int q = start_[b]; q < start_[b + 1]; ++q) {
          const int t = items_[q];
          const double d = xyDistance(itm_.centroid[t], at);
          if (d > radius || d >= best.second) continue;
          ring.push_back(keyOf(d, t));
          nearest = std::min(nearest, static_cast<float>(d));
          farthest = std::max(farthest, static_cast<float>(d));
        }
      }
    }
    if (ring.empty()) continue;
    const int shells = static_cast<int>(std::clamp<std::size_t>(ring.size() / 32, 1, 1024));
    const float scale = farthest > nearest ? float(shells) / (farthest - nearest) : 0.0f;
    auto shellOf = [&](std::uint64_t key) { return std::min(shells - 1, static_cast<int>((distanceOf(key) - nearest) * scale)); };
    shell_start.assign(shells + 1, 0);
    for (const std::uint64_t key : ring) ++shell_start[shellOf(key) + 1];
    for (int s = 0; s < shells; ++s) shell_start[s + 1] += shell_start[s];
    shelled.resize(ring.size());
    {
      std::vector<int> fill(shell_start.begin(), shell_start.end() - 1);
      for (const std::uint64_t key : ring) shelled[fill[shellOf(key)]++] = key;
    }
    // Nearest first, so `accept` (which may be costly) is asked as few times as possible.
    for (int s = 0; s < shells; ++s) {
      const auto first = shelled.begin() + shell_start[s], last = shelled.begin() + shell_start[s + 1];
      std::sort(first, last);
      bool accepted = false;
      for (auto it = first; it != last; ++it) {
        if (it != first && *it == *(it - 1)) continue;  // a cell listed in two bins of the ring
        const int t = static_cast<int>(*it & 0xffffffffu);
        const double d = xyDistance(itm_.centroid[t], at);
        if (d < best.second && accept(t)) {
          best = {t, d};
          accepted = true;
          // Only cells of the same float distance can still be exactly nearer.
          while (it + 1 != last && (*(it + 1) >> 32) == (*it >> 32)) {
            ++it;
            const int u = static_cast<int>(*it & 0xffffffffu);
            const double du = xyDistance(itm_.centroid[u], at);
            if (du < best.second && accept(u)) best = {u, du};
          }
          break;
        }
      }
      if (accepted) break;
    }
  }
  return best;
}

}  // namespace itmnav::planning
