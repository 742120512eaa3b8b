#include "itmnav/terrain/itm.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "itmnav/core/errors.h"

namespace itmnav::terrain {

Itm buildItm(TriangleMesh mesh, const Vector& up) {
  Itm itm;
  itm.up = up.normalized();
  const std::size_t n = mesh.triangles.size();
  itm.neighbours.assign(n, {-1, -1, -1});
  itm.centroid.resize(n);
  itm.area.resize(n);
  itm.normal.resize(n);
  itm.slope.resize(n);
  auto edgeKey = [](int u, int v) {
    if (u > v) std::swap(u, v);
    return (static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint32_t>(v);
  };
  // Pass 1: cell properties and edge use counts; pass 2: link edges used exactly twice.
  std::unordered_map<std::uint64_t, int> uses;
  uses.reserve(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || static_cast<std::size_t>(tri[k]) >= mesh.vertices.size()) {
        throw InvalidArgument("buildItm: triangle " + std::to_string(t) + " has vertex index " + std::to_string(tri[k]) + " out of range");
      }
    }
    const Point &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
    const Vector cross = (b - a).cross(c - a);
    const double len = cross.norm();
    itm.area[t] = 0.5 * len;
    Vector nrm = len > 0 ? Vector(cross / len) : itm.up;
    if (nrm.dot(itm.up) < 0) nrm = -nrm;
    itm.normal[t] = nrm;
    itm.slope[t] = std::acos(std::clamp(nrm.dot(itm.up), -1.0, 1.0));
    itm.centroid[t] = (a + b + c) / 3;
    for (int k = 0; k < 3; ++k) ++uses[edgeKey(tri[k], tri[(k + 1) % 3])];
  }
  std::unordered_map<std::uint64_t, std::pair<int, int>> first;  // edge -> (triangle, edge index)
  first.reserve(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const auto key = edgeKey(tri[k], tri[(k + 1) % 3]);
      if (uses[key] != 2) continue;  // boundary, or non-manifold: treated as boundary
      const auto [it, fresh] = first.emplace(key, std::make_pair(static_cast<int>(t), k));
      if (!fresh) {
        itm.neighbours[t][k] = it->second.first;
        itm.neighbours[it->second.first][it->second.second] = static_cast<int>(t);
      }
    }
  }
  itm.mesh = std::move(mesh);
  return itm;
}

TriangleMesh itmWithAttributes(const Itm& itm) {
  TriangleMesh out = itm.mesh;
  auto& slope = out.face_attributes["slope_deg"];
  auto& area = out.face_attributes["area"];
  auto& nx = out.face_attributes["nx"];
  auto& ny = out.face_attributes["ny"];
  auto& nz = out.face_attributes["nz"];
  for (std::size_t t = 0; t < itm.cellCount(); ++t) {
    slope.values.push_back(itm.slope[t] * 180 / M_PI);
    area.values.push_back(itm.area[t]);
    nx.values.push_back(itm.normal[t].x());
    ny.values.push_back(itm.normal[t].y());
    nz.values.push_back(itm.normal[t].z());
  }
  return out;
}

}  // namespace itmnav::terrain
