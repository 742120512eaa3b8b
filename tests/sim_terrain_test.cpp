#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/geometry.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/sim/world_io.h"
#include "test_util.h"

namespace itmnav {
namespace {

sim::TerrainOptions coarse() {
  sim::TerrainOptions o;
  o.cell_m = 0.1;  // keeps the suite quick under sanitizers; the preset default is 0.05
  return o;
}

TEST(Terrain, SameSeedSameWorldBitForBit) {
  test::TempDir dir;
  const sim::World a = sim::makeMetWorld(42, coarse());
  const sim::World b = sim::makeMetWorld(42, coarse());
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.mesh.vertices[i].data(), b.mesh.vertices[i].data(), sizeof(double) * 3), 0) << i;
  }
  sim::writeWorld(dir.file("a"), a);
  sim::writeWorld(dir.file("b"), b);
  for (const char* f : {"world.ply", "world.json"}) {
    EXPECT_EQ(test::readText(dir.file(std::string("a/") + f)), test::readText(dir.file(std::string("b/") + f))) << f;
  }
  const sim::World c = sim::makeMetWorld(43, coarse());
  EXPECT_NE(test::readText(dir.file("a/world.json")), c.features.dump());
  EXPECT_FALSE(a.mesh.vertices[1000].isApprox(c.mesh.vertices[1000], 0));
}

TEST(Terrain, MetPresetHasItsFeatures) {
  const sim::World w = sim::makeMetWorld(7, coarse());
  EXPECT_DOUBLE_EQ(w.width_m, 60);
  EXPECT_DOUBLE_EQ(w.depth_m, 30);
  const Bounds b = meshBounds(w.mesh);
  EXPECT_NEAR(b.min.x(), 0, 0.5);
  EXPECT_NEAR(b.max.x(), 60, 0.5);
  // Rocks of 5-60 cm, enough of them, denser in the dense field than on the plain.
  ASSERT_GT(w.rocks.size(), 80u);
  for (const auto& r : w.rocks) {
    EXPECT_GE(2 * r.radius, 0.05 - 1e-9);
    EXPECT_LE(2 * r.radius, 0.60 + 1e-9);
  }
  const auto& fields = w.features["rock_fields"];
  auto countNear = [&](double x, double y, double radius) {
    int n = 0;
    for (const auto& r : w.rocks) n += (r.center.head<2>() - Eigen::Vector2d(x, y)).norm() < radius;
    return n;
  };
  const double dense_r = fields[0]["radius"];
  EXPECT_GT(countNear(fields[0]["x"], fields[0]["y"], dense_r), 3 * countNear(fields[2]["x"], fields[2]["y"], dense_r));
  // The hill stands above the plain and the canyon floor lies below it (global DEM).
  const auto& hill = w.features["hill"];
  const double hill_top = w.global_dem.heightAt(hill["x"], hill["y"]);
  const auto& canyon = w.features["canyon"];
  const double mid_x = 0.5 * (canyon["x_start"].get<double>() + canyon["x_end"].get<double>());
  double canyon_floor = 1e9;
  for (double y = 15; y < 30; y += 0.25) canyon_floor = std::min(canyon_floor, w.global_dem.heightAt(mid_x, y));
  EXPECT_GT(hill_top, 1.5);
  EXPECT_LT(canyon_floor, -0.8);
  EXPECT_EQ(w.global_dem.cols, 60);
  EXPECT_EQ(w.global_dem.rows, 30);
}

TEST(Terrain, WorldRoundTripsThroughDisk) {
  test::TempDir dir;
  const sim::World w = sim::makeMetWorld(3, coarse());
  sim::writeWorld(dir.file("w"), w);
  const sim::World r = sim::readWorld(dir.file("w"));
  EXPECT_EQ(r.seed, 3u);
  EXPECT_EQ(r.mesh.triangles.size(), w.mesh.triangles.size());
  EXPECT_EQ(r.rocks.size(), w.rocks.size());
  EXPECT_EQ(r.global_dem.cols, 60);
}

TEST(Terrain, WorldFromRealMarsDem) {
  const std::string path = test::sharedData("hirise-dtm-crop-1m/mars_dtm.asc");
  if (path.empty()) GTEST_SKIP() << "../shared/data/hirise-dtm-crop-1m is absent";
  sim::TerrainOptions o = coarse();
  o.cell_m = 0.2;
  const Dem dem = io::readDem(path);
  const sim::World w = sim::makeDemWorld(dem, 5, o);
  EXPECT_NEAR(w.width_m, 70 * 1.01, 1e-9);
  EXPECT_NEAR(w.depth_m, 120 * 1.01, 1e-9);
  // The fine surface follows the DEM within the added detail, away from rocks.
  int checked = 0;
  double sum = 0;
  for (int r = 5; r < dem.rows - 5; r += 17) {
    for (int c = 5; c < dem.cols - 5; c += 13) {
      const double x = (c + 0.5) * dem.cell_x, y = w.depth_m - (r + 0.5) * dem.cell_y;
      // The global map is the DEM plus the fine detail the world adds (amplitude
      // dem_detail_m; rocks sit on top); measured max 0.11 m, mean 0.03 m.
      const double d = std::abs(w.global_dem.heightAt(x, y) - dem.at(r, c));
      EXPECT_LT(d, 3 * o.dem_detail_m) << r << "," << c;
      sum += d;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
  EXPECT_LT(sum / checked, o.dem_detail_m);
  EXPECT_GT(w.rocks.size(), 50u);
}

}  // namespace
}  // namespace itmnav
