#include "itmnav/terrain/xy_coverage.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "itmnav/core/planar.h"

namespace itmnav::terrain {
namespace {

Bounds xyBox(const Point& a, const Point& b, const Point& c) {
  Bounds box;
  box.add(a);
  box.add(b);
  box.add(c);
  return box;
}

/// A convex polygon in the xy-plane, counter-clockwise: a triangle clipped by a few half-planes.
struct ConvexPiece {
  static constexpr int kCapacity = 32;
  std::array<Eigen::Vector2d, kCapacity> v;
  int n = 0;            ///< -1: clipping made more corners than it holds

  double area() const {
    double a = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d &p = v[i], &q = v[(i + 1) % n];
      a += p.x() * q.y() - p.y() * q.x();
    }
    return 0.5 * a;
  }
};

double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// The part of `in` on the left of a line (keep_left) or on its right, into `out`; `d` holds
/// each corner's orient() against the line.
void clipInto(const ConvexPiece& in, const double* d, bool keep_left, ConvexPiece& out) {
  out.n = 0;
  const double s = keep_left ? 1.0 : -1.0;
  auto put = [&](const Eigen::Vector2d& x) {
    if (out.n < 0) return;
    if (out.n == ConvexPiece::kCapacity) out.n = -1;
    else out.v[out.n++] = x;
  };
  for (int i = 0; i < in.n; ++i) {
    const int j = (i + 1) % in.n;
    const Eigen::Vector2d &p = in.v[i], &q = in.v[j];
    const double dp = s * d[i], dq = s * d[j];
    if (dp >= 0) put(p);
    if ((dp > 0 && dq < 0) || (dp < 0 && dq > 0)) put(p + (q - p) * (dp / (dp - dq)));
  }
}

/// Pieces smaller than this (square metres) are rounding, not ground.
constexpr double kNegligibleArea = 1e-12;

/// `piece` less triangle t (counter-clockwise), as up to three convex pieces appended to `out`:
/// outside edge 0; inside edge 0 and outside edge 1; inside edges 0, 1 and outside edge 2.
/// False when a piece had more corners than it can hold.
/// A piece wholly inside an edge's line is clipped by it into itself and nothing (its outside
/// part is at most corners on the line: no area), one wholly outside into itself and nothing
/// more (what remains inside is on the line, and so is all that later edges cut from it): both
/// are taken as they are, without clipping, the same pieces as the clipping gives. Pieces are
/// clipped in place, not returned (a piece of 32 corners copied twice for each edge).
bool subtract(const ConvexPiece& piece, const std::array<Eigen::Vector2d, 3>& t, std::vector<ConvexPiece>& out) {
  thread_local ConvexPiece scratch[2];
  const ConvexPiece* inside = &piece;
  int next = 0;
  double d[ConvexPiece::kCapacity];
  for (int k = 0; k < 3 && inside->n >= 3; ++k) {
    bool all_in = true, all_out = true;
    for (int i = 0; i < inside->n; ++i) {
      d[i] = orient(t[k], t[(k + 1) % 3], inside->v[i]);
      all_in = all_in && d[i] >= 0;
      all_out = all_out && d[i] <= 0;
    }
    if (all_in) continue;
    if (all_out) {
      if (inside->area() > kNegligibleArea) out.push_back(*inside);
      return true;
    }
    ConvexPiece& outside = out.emplace_back();
    clipInto(*inside, d, false, outside);
    if (outside.n < 0) {
      out.pop_back();
      return false;
    }
    if (!(outside.n >= 3 && outside.area() > kNegligibleArea)) out.pop_back();
    ConvexPiece& kept = scratch[next];
    next ^= 1;
    clipInto(*inside, d, true, kept);
    if (kept.n < 0) return false;
    inside = &kept;
  }
  return true;
}

}  // namespace

XyCoverage::XyCoverage(const TriangleMesh& mesh) {
  triangles_.reserve(mesh.triangles.size());
  std::vector<double> extents;  // of each triangle's box
  extents.reserve(mesh.triangles.size());
  for (const Triangle& x : mesh.triangles) {
    const Point &a = mesh.vertices[x[0]], &b = mesh.vertices[x[1]], &c = mesh.vertices[x[2]];
    box_.add(a), box_.add(b), box_.add(c);
    const double area = cross2(a, b, c);
    if (std::abs(area) <= 2 * kNegligibleArea) continue;  // flat seen from above: covers nothing
    XyTriangle t;
    t.corner = {a.head<2>(), area > 0 ? b.head<2>() : c.head<2>(), area > 0 ? c.head<2>() : b.head<2>()};
    t.min_x = std::min({a.x(), b.x(), c.x()}), t.max_x = std::max({a.x(), b.x(), c.x()});
    t.min_y = std::min({a.y(), b.y(), c.y()}), t.max_y = std::max({a.y(), b.y(), c.y()});
    triangles_.push_back(t);
    projected_area_ += 0.5 * std::abs(area);
    extents.push_back(std::max(t.max_x - t.min_x, t.max_y - t.min_y));
  }
  if (triangles_.empty()) return;
  const double extent = std::max({box_.max.x() - box_.min.x(), box_.max.y() - box_.min.y(), 1.0});
  tolerance_ = 1e-9 * extent;

  // Small triangles: those up to twice the median size, in bins of twice the median size.
  std::vector<double> sizes = extents;
  std::nth_element(sizes.begin(), sizes.begin() + static_cast<long>(sizes.size() / 2), sizes.end());
  const double median = std::max(sizes[sizes.size() / 2], 1e-3);
  double large_sum = 0;
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const bool small = extents[t] <= 2 * median;
    (small ? small_ : large_).ids.push_back(static_cast<int>(t));
    if (!small) large_sum += extents[t];
  }
  auto build = [&](Level& level, double bin) {
    if (level.ids.empty()) return;
    const XyGrid grid = XyGrid::covering(box_, std::max(bin, extent / 4096));
    level.bins = XyBinIndex(grid, level.ids.size(), [&](std::size_t k) {
      const XyTriangle& t = triangles_[static_cast<std::size_t>(level.ids[k])];
      Bounds b;
      b.add(Point(t.min_x, t.min_y, 0));
      b.add(Point(t.max_x, t.max_y, 0));
      return b;
    });
  };
  build(small_, 2 * median);
  build(large_, large_.ids.empty() ? 1.0 : 2 * large_sum / double(large_.ids.size()));
}

bool XyCoverage::covers(const Point& p) const {
  for (const Level* level : {&small_, &large_}) {
    if (level->ids.empty()) continue;
    const XyGrid& g = level->bins.grid();
    const int i = g.column(p.x()), j = g.row(p.y());
    if (!g.contains(i, j)) continue;
    const int bin = g.index(i, j);
    for (const int* k = level->bins.begin(bin); k != level->bins.end(bin); ++k) {
      const XyTriangle& t = triangles_[static_cast<std::size_t>(level->ids[static_cast<std::size_t>(*k)])];
      if (p.x() < t.min_x || p.x() > t.max_x || p.y() < t.min_y || p.y() > t.max_y) continue;
      const Eigen::Vector2d q = p.head<2>();
      auto left = [&](int e) {
        const Eigen::Vector2d &u = t.corner[e], &v = t.corner[(e + 1) % 3];
        return orient(u, v, q) >= -tolerance_ * (v - u).norm();
      };
      if (left(0) && left(1) && left(2)) return true;
    }
  }
  return false;
}

void XyCoverage::trianglesNear(const Point& min, const Point& max, std::vector<int>& out) const {
  out.clear();
  if (max.x() < box_.min.x() || max.y() < box_.min.y() || min.x() > box_.max.x() || min.y() > box_.max.y()) return;
  for (const Level* level : {&small_, &large_}) {
    if (level->ids.empty()) continue;
    const std::size_t from = out.size();
    const XyGrid& g = level->bins.grid();
    int bins = 0;
    g.forRange(min.x(), min.y(), max.x(), max.y(), [&](int i, int j) {
      const int bin = g.index(i, j);
      ++bins;
      for (const int* k = level->bins.begin(bin); k != level->bins.end(bin); ++k) out.push_back(level->ids[static_cast<std::size_t>(*k)]);
    });
    // One bin's triangles are already in order, each once; several bins share triangles.
    if (bins > 1) {
      std::sort(out.begin() + static_cast<long>(from), out.end());
      out.erase(std::unique(out.begin() + static_cast<long>(from), out.end()), out.end());
    }
  }
}

double uncoveredArea(const std::vector<const XyCoverage*>& coverages, const Point& a, const Point& b, const Point& c) {
  thread_local std::vector<ConvexPiece> pieces, next;
  thread_local std::vector<int> near;
  pieces.assign(1, ConvexPiece());
  ConvexPiece& first = pieces[0];
  first.n = 3;
  first.v[0] = a.head<2>();
  first.v[1] = b.head<2>();
  first.v[2] = c.head<2>();
  if (first.area() < 0) std::swap(first.v[1], first.v[2]);
  const double whole = first.area();
  if (whole <= kNegligibleArea) return 0;
  const Bounds box = xyBox(a, b, c);
  for (const XyCoverage* cov : coverages) {
    cov->trianglesNear(box.min, box.max, near);
    for (int ti : near) {
      const XyTriangle& xt = cov->xyTriangle(ti);
      if (xt.max_x <= box.min.x() || xt.min_x >= box.max.x() || xt.max_y <= box.min.y() || xt.min_y >= box.max.y()) continue;
      const std::array<Eigen::Vector2d, 3>& t = xt.corner;
      const double tx0 = xt.min_x, tx1 = xt.max_x, ty0 = xt.min_y, ty1 = xt.max_y;
      auto apart = [&](const ConvexPiece& p) {
        double px0 = p.v[0].x(), px1 = px0, py0 = p.v[0].y(), py1 = py0;
        for (int k = 1; k < p.n; ++k)
          px0 = std::min(px0, p.v[k].x()), px1 = std::max(px1, p.v[k].x()), py0 = std::min(py0, p.v[k].y()), py1 = std::max(py1, p.v[k].y());
        return px1 <= tx0 || px0 >= tx1 || py1 <= ty0 || py0 >= ty1;
      };
      // A triangle whose box meets no piece's leaves them all as they are: not copied. The
      // pieces before the first it meets are kept as they are, each box looked at once.
      const auto first = std::find_if_not(pieces.begin(), pieces.end(), apart);
      if (first == pieces.end()) continue;
      next.assign(pieces.begin(), first);
      for (auto p = first; p != pieces.end(); ++p) {
        if (p != first && apart(*p)) next.push_back(*p);
        else if (!subtract(*p, t, next)) return whole;  // cannot tell: count it all as uncovered
      }
      pieces.swap(next);
      if (pieces.empty()) return 0;
    }
  }
  double left = 0;
  for (const ConvexPiece& p : pieces) left += p.area();
  return left;
}

namespace {

/// One of `coverages` covers p.
bool coveredByAny(const std::vector<const XyCoverage*>& coverages, const Point& p) {
  return std::any_of(coverages.begin(), coverages.end(), [&](const XyCoverage* c) { return c->covers(p); });
}

/// step^2 times the number of grid samples (x0 + (i + 1/2) step, y0 + (j + 1/2) step) in the
/// box for which `count(p)` holds, rows in parallel.
template <class Count>
double sampledArea(const Bounds& box, double step, Count&& count) {
  if (box.empty() || !(step > 0)) return 0;
  const long nx = static_cast<long>(std::ceil((box.max.x() - box.min.x()) / step)),
             ny = static_cast<long>(std::ceil((box.max.y() - box.min.y()) / step));
  const long hits = tbb::parallel_reduce(
      tbb::blocked_range<long>(0, ny), 0L,
      [&](const tbb::blocked_range<long>& r, long n) {
        for (long j = r.begin(); j < r.end(); ++j)
          for (long i = 0; i < nx; ++i)
            n += count(Point(box.min.x() + (double(i) + 0.5) * step, box.min.y() + (double(j) + 0.5) * step, 0)) ? 1 : 0;
        return n;
      },
      [](long a, long b) { return a + b; });
  return double(hits) * step * step;
}

}  // namespace

double uncoveredAreaInDisk(const XyCoverage& coverage, const Point& centre, double radius, double step, const Bounds* within) {
  return uncoveredAreaInDisk(std::vector<const XyCoverage*>{&coverage}, centre, radius, step, within);
}

double uncoveredAreaInDisk(const std::vector<const XyCoverage*>& coverages, const Point& centre, double radius, double step,
                           const Bounds* within) {
  Bounds box;
  box.add(Point(centre.x() - radius, centre.y() - radius, 0));
  box.add(Point(centre.x() + radius, centre.y() + radius, 0));
  if (within) {
    box.min = box.min.cwiseMax(Point(within->min.x(), within->min.y(), box.min.z()));
    box.max = box.max.cwiseMin(Point(within->max.x(), within->max.y(), box.max.z()));
    if (box.min.x() >= box.max.x() || box.min.y() >= box.max.y()) return 0;
  }
  return sampledArea(box, step, [&](const Point& p) { return xyDistance(p, centre) <= radius && !coveredByAny(coverages, p); });
}

double areaOutside(const XyCoverage& surface, const std::vector<const XyCoverage*>& seen, double step) {
  return sampledArea(surface.bounds(), step, [&](const Point& p) { return surface.covers(p) && !coveredByAny(seen, p); });
}

}  // namespace itmnav::terrain
