#include "planning_mesh.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <vector>

#include "itmnav/sim/random.h"

namespace itmnav::test {
namespace {

double cross2(const Point& a, const Point& b, const Point& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

double pointSegment(const Point& p, const Point& a, const Point& b) {
  const Eigen::Vector2d d(b.x() - a.x(), b.y() - a.y()), w(p.x() - a.x(), p.y() - a.y());
  const double t = d.squaredNorm() > 0 ? std::clamp(w.dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (w - t * d).norm();
}

}  // namespace

terrain::Itm randomTerrain(std::uint64_t seed) {
  sim::Rng rng(seed);
  const double a = rng.uniform(0.05, 0.3), k = rng.uniform(0.5, 2.0), ph = rng.uniform(0, 6);
  std::vector<std::array<double, 3>> holes;
  for (int h = 0; h < 6; ++h) holes.push_back({rng.uniform(0.5, 5.5), rng.uniform(0.5, 5.5), rng.uniform(0.2, 0.6)});
  const std::uint64_t noise = rng.next();
  return heightFieldItm(
      30, 0.2,
      [=](double x, double y) {
        return a * std::sin(k * x + ph) * std::cos(k * y) +
               0.02 * sim::hashedNormal(sim::hashCombine(noise, static_cast<std::uint64_t>(x * 1000 + 7 * y * 1000)));
      },
      [holes](double x, double y) {
        for (const auto& h : holes)
          if (std::hypot(x - h[0], y - h[1]) < h[2]) return true;
        return false;
      });
}

std::pair<int, double> nearestCellBruteForce(const terrain::Itm& itm, double x, double y, double radius,
                                             const std::function<bool(int)>& accept) {
  std::pair<int, double> best(-1, std::numeric_limits<double>::infinity());
  for (std::size_t c = 0; c < itm.cellCount(); ++c) {
    const double d = std::hypot(itm.centroid[c].x() - x, itm.centroid[c].y() - y);
    if (d <= radius && d < best.second && accept(static_cast<int>(c))) best = {static_cast<int>(c), d};
  }
  return best;
}

terrain::Itm heightFieldItm(int n, double cell, const std::function<double(double, double)>& height,
                            const std::function<bool(double, double)>& cut) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(i * cell, j * cell, height(i * cell, j * cell));
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      for (const Triangle& t : {Triangle(id(i, j), id(i + 1, j), id(i + 1, j + 1)), Triangle(id(i, j), id(i + 1, j + 1), id(i, j + 1))}) {
        const Point c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3;
        if (cut && cut(c.x(), c.y())) continue;
        m.triangles.push_back(t);
      }
    }
  return terrain::buildItm(std::move(m));
}

bool segmentCoveredBruteForce(const terrain::Itm& itm, const Point& a, const Point& b, const std::vector<int>& cells) {
  std::vector<double> cuts{0.0, 1.0};
  for (int c : cells) {
    const auto& t = itm.mesh.triangles[c];
    for (int k = 0; k < 3; ++k) {
      const Point &p = itm.mesh.vertices[t[k]], &q = itm.mesh.vertices[t[(k + 1) % 3]];
      const double d1 = cross2(p, q, a), d2 = cross2(p, q, b);
      if ((d1 > 0) == (d2 > 0) || d1 == d2) continue;
      cuts.push_back(d1 / (d1 - d2));
    }
  }
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t k = 1; k < cuts.size(); ++k) {
    if (cuts[k] - cuts[k - 1] < 1e-12) continue;
    const Point m = a + 0.5 * (cuts[k] + cuts[k - 1]) * (b - a);
    bool inside = false;
    for (int c : cells) {
      const auto& t = itm.mesh.triangles[c];
      const Point &p = itm.mesh.vertices[t[0]], &q = itm.mesh.vertices[t[1]], &r = itm.mesh.vertices[t[2]];
      const double sign = cross2(p, q, r) > 0 ? 1 : -1, eps = -1e-12;
      if (sign * cross2(p, q, m) >= eps && sign * cross2(q, r, m) >= eps && sign * cross2(r, p, m) >= eps) {
        inside = true;
        break;
      }
    }
    if (!inside) return false;
  }
  return true;
}

double boundaryClearanceBruteForce(const terrain::Itm& itm, const Point& a, const Point& b) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < itm.cellCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (itm.neighbours[t][k] >= 0) continue;
      const Point &p = itm.mesh.vertices[itm.mesh.triangles[t][k]], &q = itm.mesh.vertices[itm.mesh.triangles[t][(k + 1) % 3]];
      const double d1 = cross2(a, b, p), d2 = cross2(a, b, q), d3 = cross2(p, q, a), d4 = cross2(p, q, b);
      if ((d1 > 0) != (d2 > 0) && (d3 > 0) != (d4 > 0)) return 0;
      best = std::min({best, pointSegment(a, p, q), pointSegment(b, p, q), pointSegment(p, a, b), pointSegment(q, a, b)});
    }
  return best;
}

}  // namespace itmnav::test
