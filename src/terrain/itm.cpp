#include "itmnav/terrain/itm.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "itmnav/core/errors.h"

namespace itmnav::terrain {

namespace {

/// Per-cell area, unit normal (turned to `up`), slope and, when asked, centroid.
struct CellGeometry {
  std::vector<double> area, slope;
  std::vector<Vector> normal;
  std::vector<Point> centroid;
};

CellGeometry cellGeometry(const TriangleMesh& mesh, const Vector& up, bool centroids) {
  const std::size_t n = mesh.triangles.size();
  CellGeometry g;
  g.area.resize(n);
  g.slope.resize(n);
  g.normal.resize(n);
  if (centroids) g.centroid.resize(n);
  for (std::size_t t = 0; t < n; ++t) {  // first, so that the first bad triangle is the one named
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || static_cast<std::size_t>(tri[k]) >= mesh.vertices.size()) {
        throw InvalidArgument("buildItm: triangle " + std::to_string(t) + " has vertex index " + std::to_string(tri[k]) + " out of range");
      }
    }
  }
  // Cells are independent: in parallel (an acos each is most of it).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      const auto& tri = mesh.triangles[t];
      const Point &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
      const Vector cross = (b - a).cross(c - a);
      const double len = cross.norm();
      g.area[t] = 0.5 * len;
      Vector nrm = len > 0 ? Vector(cross / len) : up;
      if (nrm.dot(up) < 0) nrm = -nrm;
      g.normal[t] = nrm;
      g.slope[t] = std::acos(std::clamp(nrm.dot(up), -1.0, 1.0));
      if (centroids) g.centroid[t] = (a + b + c) / 3;
    }
  });
  return g;
}

void addCellAttributes(TriangleMesh& out, const std::vector<double>& slope, const std::vector<double>& area,
                       const std::vector<Vector>& normal) {
  const std::size_t n = slope.size();
  auto& slope_deg = out.face_attributes["slope_deg"].values;
  auto& areas = out.face_attributes["area"].values;
  auto& nx = out.face_attributes["nx"].values;
  auto& ny = out.face_attributes["ny"].values;
  auto& nz = out.face_attributes["nz"].values;
  for (auto* v : {&slope_deg, &areas, &nx, &ny, &nz}) v->reserve(v->size() + n);
  for (std::size_t t = 0; t < n; ++t) {
    slope_deg.push_back(slope[t] * 180 / M_PI);
    areas.push_back(area[t]);
    nx.push_back(normal[t].x());
    ny.push_back(normal[t].y());
    nz.push_back(normal[t].z());
  }
}

}  // namespace

Itm buildItm(TriangleMesh mesh, const Vector& up) {
  Itm itm;
  itm.up = up.normalized();
  const std::size_t n = mesh.triangles.size();
  itm.neighbours.assign(n, {-1, -1, -1});
  // Pass 1: cell properties.
  CellGeometry g = cellGeometry(mesh, itm.up, true);
  itm.area = std::move(g.area);
  itm.slope = std::move(g.slope);
  itm.normal = std::move(g.normal);
  itm.centroid = std::move(g.centroid);
  // Pass 2: edges bucketed by their lower vertex (counting sort), then matched by the higher
  // one within each bucket; an edge used exactly twice links its two triangles.
  const std::size_t nv = mesh.vertices.size();
  std::vector<int> first(nv + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++first[std::min(tri[k], tri[(k + 1) % 3]) + 1];
  for (std::size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  struct EdgeUse {
    int other;      // the higher vertex
    int half_edge;  // 3 * triangle + k
  };
  std::vector<EdgeUse> uses(3 * n);
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const int u = mesh.triangles[t][k], v = mesh.triangles[t][(k + 1) % 3];
      uses[fill[std::min(u, v)]++] = {std::max(u, v), static_cast<int>(3 * t + k)};
    }
  for (std::size_t v = 0; v < nv; ++v) {
    const auto b = uses.begin() + first[v], e = uses.begin() + first[v + 1];
    std::sort(b, e, [](const EdgeUse& x, const EdgeUse& y) { return x.other != y.other ? x.other < y.other : x.half_edge < y.half_edge; });
    for (auto i = b; i != e;) {
      auto j = i;
      while (j != e && j->other == i->other) ++j;
      if (j - i == 2) {  // else a boundary, or non-manifold: treated as boundary
        const int h0 = i->half_edge, h1 = (i + 1)->half_edge;
        itm.neighbours[h0 / 3][h0 % 3] = h1 / 3;
        itm.neighbours[h1 / 3][h1 % 3] = h0 / 3;
      }
      i = j;
    }
  }
  itm.mesh = std::move(mesh);
  return itm;
}

TriangleMesh itmWithAttributes(const Itm& itm) {
  TriangleMesh out = itm.mesh;
  addCellAttributes(out, itm.slope, itm.area, itm.normal);
  return out;
}

TriangleMesh withCellAttributes(TriangleMesh mesh, const Vector& up) {
  const CellGeometry g = cellGeometry(mesh, up.normalized(), false);
  addCellAttributes(mesh, g.slope, g.area, g.normal);
  return mesh;
}

}  // namespace itmnav::terrain
