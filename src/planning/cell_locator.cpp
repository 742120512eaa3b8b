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
  const XyGrid grid = XyGrid::covering(box, std::max({2 * extent / double(n), std::sqrt(area / (4.0 * double(n))), 1e-3}));
  index_ = XyBinIndex(grid, n, [&](std::size_t t) {
    Bounds tb;
    for (int k = 0; k < 3; ++k) tb.add(itm.mesh.vertices[itm.mesh.triangles[t][k]]);
    return tb;
  });
}

int CellLocator::locate(double x, double y, std::optional<double> z) const {
  if (index_.empty() || !std::isfinite(x) || !std::isfinite(y)) return -1;
  const XyGrid& g = index_.grid();
  const double fx = (x - g.x0) / g.bin, fy = (y - g.y0) / g.bin;
  if (fx < 0 || fy < 0 || fx >= g.nx || fy >= g.ny) return -1;
  const int b = g.index(static_cast<int>(fx), static_cast<int>(fy));
  int best = -1;
  double best_score = std::numeric_limits<double>::infinity();
  for (const int* it = index_.begin(b); it != index_.end(b); ++it) {
    const int t = *it;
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
  if (!index_.empty()) {
    const XyGrid& g = index_.grid();
    g.forRange(x - radius, y - radius, x + radius, y + radius, [&](int i, int j) {
      const int b = g.index(i, j);
      for (const int* it = index_.begin(b); it != index_.end(b); ++it) {
        const double d = xyDistance(itm_.centroid[*it], Point(x, y, 0));
        if (d <= radius) found.emplace_back(d, *it);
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
  if (index_.empty()) return best;
  const XyGrid& g = index_.grid();
  const int ci = g.column(x), cj = g.row(y);
  const int rings = static_cast<int>(std::ceil(radius / g.bin)) + 1;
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
    if (best.first >= 0 && best.second <= (k - 1) * g.bin) break;
    ring.clear();
    float nearest = std::numeric_limits<float>::infinity(), farthest = 0;
    g.forRing(ci, cj, k, [&](int i, int j) {
      const int b = g.index(i, j);
      for (const int* it = index_.begin(b); it != index_.end(b); ++it) {
        const int t = *it;
        const double d = xyDistance(itm_.centroid[t], at);
        if (d > radius || d >= best.second) continue;
        ring.push_back(keyOf(d, t));
        nearest = std::min(nearest, static_cast<float>(d));
        farthest = std::max(farthest, static_cast<float>(d));
      }
      return true;
    });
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
