#include "itmnav/terrain/polar_mesh.h"

#include "itmnav/core/geometry.h"

namespace itmnav::terrain {

PolarMesh withTriangles(const PolarMesh& in, std::vector<Triangle> triangles) {
  PolarMesh out;
  out.full_turn = in.full_turn;
  out.sensor_pose = in.sensor_pose;
  std::vector<int> remap(in.vertexCount(), -1);
  int used = 0;
  for (Triangle& tri : triangles)
    for (int k = 0; k < 3; ++k) {
      int& r = remap[tri[k]];
      if (r < 0) r = used++;
      tri[k] = r;
    }
  out.mesh.vertices.resize(used);
  out.azimuth.resize(used);
  out.elevation.resize(used);
  out.range.resize(used);
  out.sample.resize(used);
  for (std::size_t v = 0; v < remap.size(); ++v) {
    const int r = remap[v];
    if (r < 0) continue;
    out.mesh.vertices[r] = in.mesh.vertices[v];
    out.azimuth[r] = in.azimuth[v];
    out.elevation[r] = in.elevation[v];
    out.range[r] = in.range[v];
    out.sample[r] = in.sample[v];
  }
  out.mesh.triangles = std::move(triangles);
  return out;
}

PolarMesh subsetTriangles(const PolarMesh& in, const std::vector<int>& keep) {
  std::vector<Triangle> triangles;
  triangles.reserve(keep.size());
  for (int t : keep) triangles.push_back(in.mesh.triangles[t]);
  return withTriangles(in, std::move(triangles));
}

TriangleMesh worldFrameMesh(const PolarMesh& m) { return transformed(m.mesh, m.sensor_pose); }

}  // namespace itmnav::terrain
