#include "mesh_checks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include "itmnav/core/geometry.h"

namespace itmnav::test {
namespace {

using Tri2 = std::array<Eigen::Vector2d, 3>;

Tri2 unwrapped(const terrain::PolarMesh& m, int t) {
  const auto& tri = m.mesh.triangles[t];
  Tri2 out;
  const double a0 = m.azimuth[tri[0]];
  for (int k = 0; k < 3; ++k) {
    out[k] = Eigen::Vector2d(a0 + wrapPi(m.azimuth[tri[k]] - a0), m.elevation[tri[k]]);
  }
  return out;
}

bool separated(const Tri2& a, const Tri2& b) {
  for (const Tri2* t : {&a, &b}) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d e = (*t)[(k + 1) % 3] - (*t)[k];
      const Eigen::Vector2d n(-e.y(), e.x());
      const double scale = n.norm();
      if (scale == 0) continue;
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b) bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      const double eps = 1e-9 * scale * scale;
      if (amax <= bmin + eps || bmax <= amin + eps) return true;
    }
  }
  return false;
}

std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

std::unordered_map<std::uint64_t, int> edgeUse(const TriangleMesh& m) {
  std::unordered_map<std::uint64_t, int> use;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++use[edgeKey(t[k], t[(k + 1) % 3])];
  }
  return use;
}

}  // namespace

std::size_t countParamOverlapsBrute(const terrain::PolarMesh& m) {
  const std::size_t n = m.triangleCount();
  std::vector<Tri2> tris(n);
  for (std::size_t t = 0; t < n; ++t) tris[t] = unwrapped(m, static_cast<int>(t));
  std::size_t overlaps = 0;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
        Tri2 moved = tris[b];
        for (auto& p : moved) p.x() += shift;
        if (!separated(tris[a], moved)) {
          ++overlaps;
          break;
        }
      }
    }
  }
  return overlaps;
}

namespace {

double turnAt(const Tri2& t, int k) {
  const Eigen::Vector2d u = t[(k + 1) % 3] - t[k], v = t[(k + 2) % 3] - t[k];
  return std::atan2(std::abs(u.x() * v.y() - u.y() * v.x()), u.dot(v));
}

bool segmentsCross(Eigen::Vector2d a, Eigen::Vector2d b, Eigen::Vector2d c, Eigen::Vector2d d) {
  auto o = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  const double d1 = o(a, b, c), d2 = o(a, b, d), d3 = o(c, d, a), d4 = o(c, d, b);
  const double eps = 1e-15;
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

}  // namespace

EmbeddingDefects checkEmbedding(const terrain::PolarMesh& m) {
  EmbeddingDefects d;
  d.misoriented = countMisoriented(m);
  // Directed edges: each may appear once; its reverse at most once.
  std::unordered_map<std::uint64_t, int> directed;
  for (const auto& t : m.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto key = (static_cast<std::uint64_t>(t[k]) << 32) | static_cast<std::uint32_t>(t[(k + 1) % 3]);
      if (++directed[key] > 1) ++d.bad_edges;
    }
  }
  std::vector<double> turn(m.vertexCount(), 0.0);
  std::vector<char> on_boundary(m.vertexCount(), 0);
  std::vector<std::pair<int, int>> boundary;
  for (const auto& [key, count] : directed) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xFFFFFFFFu);
    const auto rev = (static_cast<std::uint64_t>(b) << 32) | static_cast<std::uint32_t>(a);
    if (!directed.count(rev)) {
      on_boundary[a] = on_boundary[b] = 1;
      boundary.emplace_back(a, b);
    }
  }
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Tri2 p = unwrapped(m, static_cast<int>(t));
    for (int k = 0; k < 3; ++k) turn[m.mesh.triangles[t][k]] += turnAt(p, k);
  }
  for (std::size_t v = 0; v < m.vertexCount(); ++v) {
    if (turn[v] > 0 && !on_boundary[v] && std::abs(turn[v] - 2 * M_PI) > 1e-6) ++d.bad_vertex_turns;
    if (on_boundary[v] && turn[v] > 2 * M_PI + 1e-6) ++d.bad_vertex_turns;
  }
  // Boundary edges must not cross (binned by the median boundary edge length).
  if (!boundary.empty()) {
    std::vector<std::array<Eigen::Vector2d, 2>> seg;
    std::vector<double> len;
    for (const auto& [a, b] : boundary) {
      const Eigen::Vector2d pa(m.azimuth[a], m.elevation[a]);
      const Eigen::Vector2d pb(m.azimuth[a] + wrapPi(m.azimuth[b] - m.azimuth[a]), m.elevation[b]);
      seg.push_back({pa, pb});
      len.push_back((pb - pa).norm());
    }
    std::nth_element(len.begin(), len.begin() + len.size() / 2, len.end());
    const double cell = std::max(2 * len[len.size() / 2], 1e-6);
    std::unordered_map<std::uint64_t, std::vector<int>> bins;
    for (std::size_t i = 0; i < seg.size(); ++i) {
      for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
        const Eigen::Vector2d lo = seg[i][0].cwiseMin(seg[i][1]), hi = seg[i][0].cwiseMax(seg[i][1]);
        for (long x = std::lround(std::floor((lo.x() + shift) / cell)); x <= std::lround(std::floor((hi.x() + shift) / cell)); ++x)
          for (long y = std::lround(std::floor(lo.y() / cell)); y <= std::lround(std::floor(hi.y() / cell)); ++y)
            bins[(static_cast<std::uint64_t>(x + (1 << 20)) << 32) | static_cast<std::uint32_t>(y + (1 << 20))].push_back(static_cast<int>(i));
      }
    }
    std::unordered_map<std::uint64_t, char> tested;
    for (const auto& [key, list] : bins) {
      for (std::size_t i = 0; i < list.size(); ++i) {
        for (std::size_t j = i + 1; j < list.size(); ++j) {
          const int a = std::min(list[i], list[j]), b = std::max(list[i], list[j]);
          if (a == b || !tested.emplace(edgeKey(a, b), 1).second) continue;
          for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
            const Eigen::Vector2d s(shift, 0);
            if (segmentsCross(seg[a][0], seg[a][1], seg[b][0] + s, seg[b][1] + s)) {
              ++d.boundary_crossings;
              break;
            }
          }
        }
      }
    }
  }
  return d;
}

std::size_t countMisoriented(const terrain::PolarMesh& m) {
  std::size_t bad = 0;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Tri2 p = unwrapped(m, static_cast<int>(t));
    const Eigen::Vector2d e1 = p[1] - p[0], e2 = p[2] - p[0];
    if (e1.x() * e2.y() - e1.y() * e2.x() >= 0) ++bad;
  }
  return bad;
}

std::size_t countBoundaryEdges(const TriangleMesh& m) {
  std::size_t n = 0;
  for (const auto& [k, c] : edgeUse(m)) n += c == 1;
  return n;
}

std::size_t countNonManifoldEdges(const TriangleMesh& m) {
  std::size_t n = 0;
  for (const auto& [k, c] : edgeUse(m)) n += c > 2;
  return n;
}

}  // namespace itmnav::test
