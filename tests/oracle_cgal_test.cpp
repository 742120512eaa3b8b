// Independent oracles from CGAL (GPL: linked into this test program only, never into the
// library or the CLI). The decimator, the bound measurement and the brute-force oracles of the
// other tests all rest on itmnav's own point-to-triangle distance; these check it, and the
// decimation bound itself, against CGAL's exact kernel and its AABB tree.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "itmnav/core/distance.h"
#include "itmnav/terrain/delaunay_2d.h"
#include "itmnav/terrain/artifact_filters.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/spatial/ray_caster.h"
#include "itmnav/terrain/polar_triangulation.h"
#include "test_util.h"

#ifdef ITMNAV_HAVE_CGAL
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#endif

namespace itmnav {
namespace {

/// Samples per triangle side in the reverse check: fewer under the sanitizers (slower by 10x).
constexpr int kSanitizedSamples = test::kSanitizedBuild ? 2 : 5;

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

TEST(OracleCgal, DelaunayMatchesCgalAcrossTheWholeLattice) {
#ifndef ITMNAV_HAVE_CGAL
  GTEST_SKIP() << "CGAL not found at configure time (scripts/install-deps.sh installs it)";
#else
  // Points in general position (no four co-circular: the triangulation is unique) on integer
  // lattice nodes spanning the whole 2^29 that delaunay2d accepts: the in-circle products then
  // reach 2^118 and the Hilbert keys use every level. Two rows (y 0 and 1) make a nearly
  // collinear set whose first triangles are long slivers and whose hull edges are long.
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Dt = CGAL::Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb>>;
  const double span = double(1 << 29);
  std::mt19937_64 rng(29);
  for (const auto& [height, count] : {std::pair{span, 3000}, std::pair{1.0, 300}}) {
    SCOPED_TRACE("height " + std::to_string(height));
    std::uniform_int_distribution<long long> x(0, (1ll << 29)), y(0, static_cast<long long>(height));
    std::vector<Eigen::Vector2d> pts;
    std::vector<std::pair<K::Point_2, int>> cgal_pts;
    for (int i = 0; i < count; ++i) {
      pts.emplace_back(double(x(rng)), double(y(rng)));
      cgal_pts.emplace_back(K::Point_2(pts.back().x(), pts.back().y()), i);
    }
    pts.emplace_back(0, 0), pts.emplace_back(span, 0);  // the span in x is the whole lattice
    cgal_pts.emplace_back(K::Point_2(0, 0), count), cgal_pts.emplace_back(K::Point_2(span, 0), count + 1);
    const terrain::Delaunay2dResult ours = terrain::delaunay2d(pts, 1.0);
    ASSERT_TRUE(std::all_of(ours.duplicate_of.begin(), ours.duplicate_of.end(), [](int d) { return d < 0; }));
    Dt dt(cgal_pts.begin(), cgal_pts.end());
    auto sorted = [](std::array<int, 3> t) {
      std::sort(t.begin(), t.end());
      return t;
    };
    std::vector<std::array<int, 3>> mine, theirs;
    for (const auto& t : ours.triangles) mine.push_back(sorted({t[0], t[1], t[2]}));
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
      theirs.push_back(sorted({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()}));
    std::sort(mine.begin(), mine.end());
    std::sort(theirs.begin(), theirs.end());
    EXPECT_EQ(mine.size(), theirs.size());
    EXPECT_TRUE(mine == theirs);
  }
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

#ifdef ITMNAV_HAVE_CGAL
using Fast = CGAL::Simple_cartesian<double>;
using FastTree = CGAL::AABB_tree<CGAL::AABB_traits<Fast, CGAL::AABB_triangle_primitive<Fast, std::vector<Fast::Triangle_3>::iterator>>>;

/// The largest distance, by CGAL's AABB tree, from the points of `from` (its vertices and, in
/// each triangle, a barycentric grid of `k` steps a side) to the surface of `to`.
double hausdorffOneWay(const TriangleMesh& from, const TriangleMesh& to, int k) {
  auto q = [](const Point& x) { return Fast::Point_3(x.x(), x.y(), x.z()); };
  std::vector<Fast::Triangle_3> triangles;
  for (const auto& t : to.triangles) triangles.emplace_back(q(to.vertices[t[0]]), q(to.vertices[t[1]]), q(to.vertices[t[2]]));
  FastTree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  double worst = 0;
  for (const auto& t : from.triangles)
    for (int i = 0; i <= k; ++i)
      for (int j = 0; i + j <= k; ++j) {
        const double a = double(i) / k, b = double(j) / k;
        const Point p = (1 - a - b) * from.vertices[t[0]] + a * from.vertices[t[1]] + b * from.vertices[t[2]];
        worst = std::max(worst, std::sqrt(tree.squared_distance(q(p))));
      }
  return worst;
}
#endif

/// The default bound, Euclidean both ways, checked by CGAL on a sampled ITM: every filtered
/// point within the bound of the ITM, every sampled point of the ITM within it of the filtered
/// mesh. On a box, on a grazing sick360 scan of the MET terrain and on the real OS0-128 frame.
TEST(OracleCgal, TheEuclideanBoundHoldsBothWaysByCgalsAabbTree) {
#ifndef ITMNAV_HAVE_CGAL
  GTEST_SKIP() << "CGAL not found at configure time (scripts/install-deps.sh installs it)";
#else
  std::vector<std::pair<std::string, PolarScan>> scans;
  scans.emplace_back("box", test::boxScan(0.005, 1.0));
  {
    sim::TerrainOptions t;
    t.cell_m = 0.1;
    const sim::World w = sim::makeMetWorld(1, t);
    const spatial::RayCaster caster(w.mesh);
    scans.emplace_back("sick360 on MET", sim::simulateScan(caster, sim::sensorPoseAt(caster, 30, 15, 0, 0.8), sim::sensorPreset("sick360")));
  }
  const std::string os0 = test::sharedData("ouster-sdk-range-images/OS-0-128-U1_v2.3.0_1024x10.polar.csv");
  if (std::filesystem::exists(os0)) scans.emplace_back("OS0-128", io::readScan(os0));
  for (const auto& [name, scan] : scans) {
    const auto filtered = terrain::filterArtifacts(terrain::triangulatePolar(scan));
    terrain::DecimationOptions o;
    ASSERT_EQ(o.bound, terrain::DecimationBound::both);  // the default
    terrain::DecimationStats st;
    const auto dec = terrain::decimate(filtered, o, &st);
    ASSERT_LT(dec.triangleCount(), 0.7 * filtered.triangleCount()) << name;  // OS0-128: noise near the bound
    // Forward: the filtered points to the ITM; reverse: the ITM, sampled, to the filtered mesh.
    TriangleMesh points = filtered.mesh;
    points.triangles.clear();
    for (int v = 0; v < static_cast<int>(points.vertices.size()); ++v) points.triangles.push_back({v, v, v});
    const double forward = hausdorffOneWay(points, dec.mesh, 1);
    const double reverse = hausdorffOneWay(dec.mesh, filtered.mesh, kSanitizedSamples);
    EXPECT_LE(forward, o.max_error_m + 1e-9) << name;
    EXPECT_LE(reverse, o.max_error_m + 1e-9) << name << ", " << dec.triangleCount() << " triangles";
    EXPECT_GT(reverse, 0.3 * o.max_error_m) << name;  // not vacuous
  }
  if (!std::filesystem::exists(os0)) GTEST_SKIP() << "checked the box and sick360 scans; the OS0-128 frame is absent: " << os0;
#endif
}

}  // namespace
}  // namespace itmnav
