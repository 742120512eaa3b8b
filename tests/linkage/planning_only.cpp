// Built against itmnav::planning alone (tests/CMakeLists.txt): plans across a small flat grid and
// prints the status. ModuleLinkage checks with ldd and nm that neither GDAL nor Embree is in it.
#include <cstdio>

#include "itmnav/planning/planner.h"

int main() {
  using namespace itmnav;
  TriangleMesh mesh;
  const int n = 41;  // 41 x 41 vertices, 0.25 m apart: a 10 m square
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) mesh.vertices.emplace_back(0.25 * x, 0.25 * y, 0.0);
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  const terrain::Itm itm = terrain::buildItm(std::move(mesh));
  const planning::PlanResult r = planning::plan(itm, Point(1, 1, 0), Point(9, 8, 0));
  std::printf("%s %.3f\n", planning::statusName(r.status), r.stats.length_m);
  return r.status == planning::PlanStatus::ok ? 0 : 1;
}
