// Collapses the decimation must refuse, each pinned on a small flat mesh (where the bound
// refuses nothing inside, so only the topology and the parameter plane can): a hole must stay
// open (the link condition), a bow-tie vertex must stay, a concave boundary corner must not
// slide, no triangle may degenerate into a sliver, and a 360-degree scan keeps its seam.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "itmnav/core/geometry.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/terrain/polar_triangulation.h"
#include "mesh_checks.h"

namespace itmnav {
namespace {

/// An organized scan of the plane z = -1 (the sensor 1 m above it): cols x rows directions.
PolarScan planeScan(int cols, int rows, double az_span, double el0 = -0.9, double el1 = -0.3) {
  PolarScan s;
  s.rows = rows;
  s.cols = cols;
  const bool full = std::abs(az_span - 2 * M_PI) < 1e-12;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      PolarSample p;
      p.azimuth = c * az_span / (full ? cols : cols - 1);
      p.elevation = el0 + r * (el1 - el0) / (rows - 1);
      p.range = -1 / std::sin(p.elevation);
      p.row = r;
      p.col = c;
      s.samples.push_back(p);
    }
  return s;
}

/// Whether (az, el) lies inside a triangle of m in the parameter plane (azimuths unwrapped).
bool covered(const terrain::PolarMesh& m, double az, double el) {
  for (const auto& t : m.mesh.triangles) {
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) {
      const double d = std::remainder(m.azimuth[t[k]] - az, 2 * M_PI);
      p[k] = {az + d, m.elevation[t[k]]};
    }
    auto side = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (b - a).x() * (el - a.y()) - (b - a).y() * (az - a.x());
    };
    const double s0 = side(p[0], p[1]), s1 = side(p[1], p[2]), s2 = side(p[2], p[0]);
    if ((s0 >= -1e-12 && s1 >= -1e-12 && s2 >= -1e-12) || (s0 <= 1e-12 && s1 <= 1e-12 && s2 <= 1e-12)) return true;
  }
  return false;
}

/// The triangles of m whose parameter-plane centroid `drop` does not take.
terrain::PolarMesh without(const terrain::PolarMesh& m, const std::function<bool(double, double)>& drop) {
  std::vector<Triangle> keep;
  for (const auto& t : m.mesh.triangles) {
    const double az = (m.azimuth[t[0]] + m.azimuth[t[1]] + m.azimuth[t[2]]) / 3;
    const double el = (m.elevation[t[0]] + m.elevation[t[1]] + m.elevation[t[2]]) / 3;
    if (!drop(az, el)) keep.push_back(t);
  }
  return terrain::withTriangles(m, keep);
}

bool hasSample(const terrain::PolarMesh& m, int sample) {
  for (const auto& t : m.mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (m.sample[t[k]] == sample) return true;
  return false;
}

terrain::PolarMesh decimated(const terrain::PolarMesh& m, terrain::DecimationStats* st = nullptr) {
  terrain::DecimationOptions o;
  o.target_ratio = 0.99;  // as far as the refusals allow
  return terrain::decimate(m, o, st);
}

/// Every direction of a lattice over the domain is covered after exactly when it was before.
void expectSameCoverage(const terrain::PolarMesh& before, const terrain::PolarMesh& after, double az_span) {
  int checked = 0;
  for (double az = 0.013; az < az_span; az += 0.037)
    for (double el = -0.887; el < -0.31; el += 0.029) {
      ASSERT_EQ(covered(after, az, el), covered(before, az, el)) << "at (" << az << ", " << el << ")";
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

TEST(DecimationRefusals, AFlatGridDecimatesFarWithoutSlivers) {
  const terrain::PolarMesh m = terrain::triangulatePolar(planeScan(12, 10, 0.6));
  terrain::DecimationStats st;
  const terrain::PolarMesh d = decimated(m, &st);
  // Flat: inside, the bound refuses nothing; the boundary rows lie on arcs of the plane (constant
  // elevation), whose chords the bound limits (measured: 198 -> 77 triangles).
  EXPECT_LT(d.triangleCount(), m.triangleCount() / 2);
  EXPECT_EQ(test::checkEmbedding(d).total(), 0u);
  expectSameCoverage(m, d, 0.6);
  // The grid is full of collinear triples along its rows and columns: any collapse along one
  // would leave a zero-area triangle, which must be refused.
  for (const auto& t : d.mesh.triangles) {
    const Eigen::Vector2d a(d.azimuth[t[0]], d.elevation[t[0]]), b(d.azimuth[t[1]], d.elevation[t[1]]),
        c(d.azimuth[t[2]], d.elevation[t[2]]);
    const double area2 = std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    EXPECT_GT(area2, 1e-6 * std::max((b - a).squaredNorm(), (c - a).squaredNorm()));
  }
  EXPECT_LE(st.max_assigned_error_m, 0.015);
}

TEST(DecimationRefusals, AHoleStaysOpen) {
  // Two triangles cut out in the middle: collapsing across the hole would close it (three
  // vertices sharing neighbours with no triangle between them: the link condition).
  const terrain::PolarMesh grid = terrain::triangulatePolar(planeScan(12, 10, 0.6));
  const terrain::PolarMesh m = without(grid, [](double az, double el) { return std::hypot(az - 0.3, el + 0.6) < 0.045; });
  ASSERT_LT(m.triangleCount(), grid.triangleCount());
  ASSERT_FALSE(covered(m, 0.3, -0.6));
  const terrain::PolarMesh d = decimated(m);
  EXPECT_FALSE(covered(d, 0.3, -0.6)) << "the hole was closed";
  EXPECT_EQ(test::checkEmbedding(d).total(), 0u);
  expectSameCoverage(m, d, 0.6);
}

TEST(DecimationRefusals, AConcaveBoundaryCornerStays) {
  // An L: the quadrant az > 0.3, el > -0.6 cut away. The reflex corner may not slide (it would
  // cover the notch) nor be slid into (the edge would cut it off).
  const terrain::PolarMesh grid = terrain::triangulatePolar(planeScan(13, 11, 0.6));
  const terrain::PolarMesh m = without(grid, [](double az, double el) { return az > 0.3 && el > -0.6; });
  const terrain::PolarMesh d = decimated(m);
  EXPECT_FALSE(covered(d, 0.45, -0.45));
  EXPECT_TRUE(covered(d, 0.15, -0.45));
  EXPECT_TRUE(covered(d, 0.45, -0.75));
  // The corner vertex: column 6 (az 0.3), row 5 (el -0.6) of the 13 x 11 grid.
  EXPECT_TRUE(hasSample(d, 5 * 13 + 6)) << "the concave corner vertex was removed";
  EXPECT_EQ(test::checkEmbedding(d).total(), 0u);
  expectSameCoverage(m, d, 0.6);
}

TEST(DecimationRefusals, ABowTieVertexIsLocked) {
  // Of an interior vertex's six triangles two opposite ones are kept: its triangles form two
  // fans meeting only at it, and no collapse may touch it.
  const terrain::PolarMesh grid = terrain::triangulatePolar(planeScan(12, 10, 0.6));
  const int v = 4 * 12 + 6;  // row 4, column 6
  int vi = -1;
  for (std::size_t i = 0; i < grid.vertexCount(); ++i)
    if (grid.sample[i] == v) vi = static_cast<int>(i);
  ASSERT_GE(vi, 0);
  std::vector<int> star;
  for (std::size_t t = 0; t < grid.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k)
      if (grid.mesh.triangles[t][k] == vi) star.push_back(static_cast<int>(t));
  ASSERT_EQ(star.size(), 6u);
  // Order the star by the angle of each triangle's centroid around v.
  auto angle = [&](int t) {
    const auto& tri = grid.mesh.triangles[t];
    const double az = (grid.azimuth[tri[0]] + grid.azimuth[tri[1]] + grid.azimuth[tri[2]]) / 3 - grid.azimuth[vi];
    const double el = (grid.elevation[tri[0]] + grid.elevation[tri[1]] + grid.elevation[tri[2]]) / 3 - grid.elevation[vi];
    return std::atan2(el, az);
  };
  std::sort(star.begin(), star.end(), [&](int a, int b) { return angle(a) < angle(b); });
  std::vector<Triangle> keep;
  for (std::size_t t = 0; t < grid.triangleCount(); ++t)
    if (std::find(star.begin(), star.end(), static_cast<int>(t)) == star.end() || static_cast<int>(t) == star[0] ||
        static_cast<int>(t) == star[3])
      keep.push_back(grid.mesh.triangles[t]);
  const terrain::PolarMesh m = terrain::withTriangles(grid, keep);
  const terrain::PolarMesh d = decimated(m);
  EXPECT_TRUE(hasSample(d, v)) << "the bow-tie vertex was collapsed";
  expectSameCoverage(m, d, 0.6);
}

TEST(DecimationRefusals, AFullTurnKeepsItsSeam) {
  // 360 degrees: the parameter plane wraps at 0 / 2 pi; collapses across the seam must see the
  // azimuths unwrapped, or triangles spanning it would flip and overlap.
  const terrain::PolarMesh m = terrain::triangulatePolar(planeScan(72, 8, 2 * M_PI, -0.9, -0.35));
  ASSERT_TRUE(m.full_turn);
  const terrain::PolarMesh d = decimated(m);
  EXPECT_LT(d.triangleCount(), m.triangleCount() * 3 / 4);  // measured: 1,008 -> 562 (the rims are arcs)
  EXPECT_EQ(test::checkEmbedding(d).total(), 0u);
  EXPECT_EQ(test::countParamOverlapsBrute(d), 0u);
  for (double az : {0.001, 0.02, 2 * M_PI - 0.02, 2 * M_PI - 0.001, M_PI})
    for (double el : {-0.85, -0.6, -0.4}) EXPECT_TRUE(covered(d, az, el)) << az << ", " << el;
}

}  // namespace
}  // namespace itmnav
