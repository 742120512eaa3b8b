// Independent oracles from CGAL (GPL: linked into this test program only, never into the
// library or the CLI). The decimator, the bound measurement and the brute-force oracles of the
// other tests all rest on itmnav's own point-to-triangle distance; these check it, and the
// decimation bound itself, against CGAL's exact kernel and its AABB tree.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "itmnav/core/distance.h"
#include "itmnav/terrain/artifact_filters.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/terrain/polar_triangulation.h"
#include "test_util.h"

#ifdef ITMNAV_HAVE_CGAL
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#endif

namespace itmnav {
namespace {

#ifdef ITMNAV_HAVE_CGAL
using Exact = CGAL::Exact_predicates_exact_constructions_kernel;

double exactDistance(const Point& p, const Point& a, const Point& b, const Point& c) {
  auto q = [](const Point& x) { return Exact::Point_3(x.x(), x.y(), x.z()); };
  return std::sqrt(CGAL::to_double(CGAL::squared_distance(q(p), Exact::Triangle_3(q(a), q(b), q(c)))));
}
#endif

TEST(OracleCgal, PointTriangleDistanceMatchesTheExactKernel) {
#ifndef ITMNAV_HAVE_CGAL
  GTEST_SKIP() << "CGAL not found at configure time (scripts/install-deps.sh installs it)";
#else
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1, 1);
  auto point = [&] { return Point(u(rng), u(rng), u(rng)); };
  int slivers = 0;
  for (int i = 0; i < 20000; ++i) {
    Point a = point(), b = point(), c = point();
    if (i % 4 == 1) c = a + (b - a) * 0.5 + Vector(1e-4 * u(rng), 1e-4 * u(rng), 1e-4 * u(rng)), ++slivers;  // a sliver
    if (i % 4 == 2) b = a + Vector(1e-3 * u(rng), 1e-3 * u(rng), 0);  // a tiny edge
    const Point p = i % 8 == 3 ? Point(a + (b - a) * u(rng) * 2) : Point(point() * 2.0);  // on an edge's line; anywhere
    const double mine = pointTriangleDistance(p, a, b, c), exact = exactDistance(p, a, b, c);
    ASSERT_NEAR(mine, exact, 1e-9 * (1 + exact)) << "draw " << i;
  }
  EXPECT_EQ(slivers, 5000);
#endif
}

TEST(OracleCgal, DecimationBoundHoldsByCgalsAabbTree) {
#ifndef ITMNAV_HAVE_CGAL
  GTEST_SKIP() << "CGAL not found at configure time (scripts/install-deps.sh installs it)";
#else
  const PolarScan scan = test::boxScan(0.005, 1.0);
  const auto filtered = terrain::filterArtifacts(terrain::triangulatePolar(scan));
  terrain::DecimationOptions o;
  terrain::DecimationStats st;
  const auto dec = terrain::decimate(filtered, o, &st);
  ASSERT_LT(dec.triangleCount(), filtered.triangleCount() / 2);

  using K = CGAL::Simple_cartesian<double>;
  std::vector<K::Triangle_3> triangles;
  auto q = [](const Point& x) { return K::Point_3(x.x(), x.y(), x.z()); };
  for (const auto& t : dec.mesh.triangles)
    triangles.emplace_back(q(dec.mesh.vertices[t[0]]), q(dec.mesh.vertices[t[1]]), q(dec.mesh.vertices[t[2]]));
  using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<K::Triangle_3>::iterator>;
  CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>> tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  double worst = 0;
  for (const Point& p : filtered.mesh.vertices) worst = std::max(worst, std::sqrt(tree.squared_distance(q(p))));
  EXPECT_LE(worst, o.max_error_m + 1e-9) << filtered.vertexCount() << " points";
  EXPECT_LE(worst, st.max_assigned_error_m + 1e-9);  // the report's max_error_m is a true bound
  EXPECT_GT(worst, 0.2 * o.max_error_m);              // and the check is not vacuous
#endif
}

}  // namespace
}  // namespace itmnav
