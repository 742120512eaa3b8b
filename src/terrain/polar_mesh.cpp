#include "itmnav/terrain/polar_mesh.h"

namespace itmnav::terrain {

PolarMesh subsetTriangles(const PolarMesh& in, const std::vector<int>& keep) {
  PolarMesh out;
  out.full_turn = in.full_turn;
  out.sensor_pose = in.sensor_pose;
  std::vector<int> remap(in.vertexCount(), -1);
  out.mesh.triangles.reserve(keep.size());
  for (int t : keep) {
    Triangle tri = in.mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      int& r = remap[tri[k]];
      if (r < 0) {
        r = static_cast<int>(out.mesh.vertices.size());
        out.mesh.vertices.push_back(in.mesh.vertices[tri[k]]);
        out.azimuth.push_back(in.azimuth[tri[k]]);
        out.elevation.push_back(in.elevation[tri[k]]);
        out.range.push_back(in.range[tri[k]]);
        out.sample.push_back(in.sample[tri[k]]);
      }
      tri[k] = r;
    }
    out.mesh.triangles.push_back(tri);
  }
  return out;
}

TriangleMesh worldFrameMesh(const PolarMesh& m) {
  TriangleMesh out = m.mesh;
  for (auto& v : out.vertices) v = m.sensor_pose * v;
  return out;
}

}  // namespace itmnav::terrain
