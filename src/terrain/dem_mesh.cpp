#include "itmnav/terrain/dem_mesh.h"

#include <cmath>
#include <vector>

namespace itmnav::terrain {

TriangleMesh demToMesh(const Dem& dem) {
  TriangleMesh m;
  std::vector<int> id(static_cast<std::size_t>(dem.rows) * dem.cols, -1);
  for (int r = 0; r < dem.rows; ++r)
    for (int c = 0; c < dem.cols; ++c) {
      if (dem.missing(r, c)) continue;
      id[static_cast<std::size_t>(r) * dem.cols + c] = static_cast<int>(m.vertices.size());
      m.vertices.emplace_back(dem.centerX(c), dem.centerY(r), dem.at(r, c));
    }
  auto v = [&](int r, int c) { return id[static_cast<std::size_t>(r) * dem.cols + c]; };
  for (int r = 0; r + 1 < dem.rows; ++r)
    for (int c = 0; c + 1 < dem.cols; ++c) {
      // Corners counter-clockwise seen from above (row r is north of row r + 1).
      const int sw = v(r + 1, c), se = v(r + 1, c + 1), ne = v(r, c + 1), nw = v(r, c);
      if (sw < 0 || se < 0 || ne < 0 || nw < 0) continue;
      // The diagonal whose end heights are closer: the split that bends the surface least.
      const double d1 = std::abs(m.vertices[sw].z() - m.vertices[ne].z()), d2 = std::abs(m.vertices[se].z() - m.vertices[nw].z());
      if (d1 <= d2) {
        m.triangles.emplace_back(sw, se, ne);
        m.triangles.emplace_back(sw, ne, nw);
      } else {
        m.triangles.emplace_back(sw, se, nw);
        m.triangles.emplace_back(se, ne, nw);
      }
    }
  return m;
}

}  // namespace itmnav::terrain
