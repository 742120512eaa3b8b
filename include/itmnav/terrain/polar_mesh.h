// A mesh built from one polar scan: 3D vertices in the sensor frame plus each vertex's polar
// coordinates, which stay the mesh's 2D parameter domain through filtering and decimation.
#pragma once

#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::terrain {

struct PolarMesh {
  TriangleMesh mesh;               ///< vertices = range x direction, sensor frame; normals face the sensor
  std::vector<double> azimuth;     ///< per vertex, radians in [0, 2*pi)
  std::vector<double> elevation;   ///< per vertex, radians
  std::vector<double> range;       ///< per vertex, metres
  std::vector<int> sample;         ///< per vertex: index of the scan sample it came from
  bool full_turn = false;          ///< azimuth wraps around (a 360 degree scan): seamless at 0/2*pi
  Pose sensor_pose = Pose::Identity();  ///< sensor frame -> world frame

  std::size_t vertexCount() const { return mesh.vertices.size(); }
  std::size_t triangleCount() const { return mesh.triangles.size(); }
};

/// A copy with only the listed triangles and the vertices they use (renumbered).
PolarMesh subsetTriangles(const PolarMesh& in, const std::vector<int>& keep);

/// `in`'s vertices under new triangles (indices into `in`); unused vertices are dropped, the
/// rest renumbered in the order the triangles first use them.
PolarMesh withTriangles(const PolarMesh& in, std::vector<Triangle> triangles);

/// Vertices moved into the world frame (`sensor_pose` applied), normals unchanged in sense.
TriangleMesh worldFrameMesh(const PolarMesh& m);

}  // namespace itmnav::terrain
