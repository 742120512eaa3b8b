// The console backend's data (apps/itmnav/console/console_data.h): only paths inside the served
// folder, the binary mesh layout the page decodes, DEM display meshes, and a cell's terms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "console/console_data.h"
#include "itmnav/core/errors.h"
#include "itmnav/io/ply.h"
#include "itmnav/planning/planner.h"
#include "itmnav/report/json.h"
#include "planning_mesh.h"
#include "test_util.h"

namespace itmnav {
namespace {
namespace fs = std::filesystem;
using cli::console::RequestError;
using cli::console::resolveInside;

int statusOf(const fs::path& root, const std::string& rel, bool directory = false) {
  try {
    resolveInside(root, rel, directory);
    return 200;
  } catch (const RequestError& e) {
    return e.status();
  }
}

TEST(ConsoleData, ServesOnlyInsideTheFolder) {
  test::TempDir dir;
  const fs::path root = dir.path() / "served";
  fs::create_directories(root / "sub");
  test::writeText((root / "a.json").string(), "{}");
  test::writeText((root / "sub" / "b.ply").string(), "x");
  test::writeText((dir.path() / "secret.txt").string(), "secret");
  fs::create_symlink(dir.path() / "secret.txt", root / "link.txt");
  fs::create_directory_symlink(dir.path(), root / "up");

  EXPECT_EQ(resolveInside(root, "a.json"), fs::weakly_canonical(root / "a.json"));
  EXPECT_EQ(statusOf(root, "sub/b.ply"), 200);
  EXPECT_EQ(statusOf(root, "sub", true), 200);
  EXPECT_EQ(statusOf(root, "", true), 200);
  EXPECT_EQ(statusOf(root, "../secret.txt"), 403);
  EXPECT_EQ(statusOf(root, "sub/../../secret.txt"), 403);
  EXPECT_EQ(statusOf(root, "sub/../a.json"), 403);  // no '..' at all, even one that stays inside
  EXPECT_EQ(statusOf(root, (dir.path() / "secret.txt").string()), 403);
  EXPECT_EQ(statusOf(root, "/etc/passwd"), 403);
  EXPECT_EQ(statusOf(root, "sub\\..\\..\\secret.txt"), 403);
  EXPECT_EQ(statusOf(root, "link.txt"), 403);      // a link leading out
  EXPECT_EQ(statusOf(root, "up/secret.txt"), 403);
  EXPECT_EQ(statusOf(root, "missing.ply"), 404);
  EXPECT_EQ(statusOf(root, "sub"), 404);           // a folder where a file is wanted
  EXPECT_EQ(statusOf(root, ""), 400);
}

TEST(ConsoleData, BinaryMeshLayout) {
  TriangleMesh m;
  m.vertices = {Point(10, 20, 1), Point(11, 20, 1), Point(10, 21, 2)};
  m.triangles = {Triangle(0, 1, 2)};
  const std::string b = cli::console::encodeMesh(m, {{"slope_deg", {12.5f}}, {"cost_per_m", {NAN}}});
  ASSERT_EQ(b.substr(0, 4), "ITMB");
  std::uint32_t hl = 0;
  std::memcpy(&hl, b.data() + 4, 4);
  ASSERT_EQ(hl % 4, 0u);
  const auto header = nlohmann::json::parse(b.substr(8, hl));
  EXPECT_EQ(header["vertices"], 3);
  EXPECT_EQ(header["faces"], 1);
  EXPECT_EQ(header["face_attributes"], nlohmann::json::array({"slope_deg", "cost_per_m"}));
  ASSERT_EQ(b.size(), 8 + hl + 3 * 12 + 12 + 2 * 4);
  const double ox = header["origin"][0], oy = header["origin"][1], oz = header["origin"][2];
  float v[9];
  std::memcpy(v, b.data() + 8 + hl, sizeof v);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(v[3 * k] + ox, m.vertices[k].x(), 1e-6);
    EXPECT_NEAR(v[3 * k + 1] + oy, m.vertices[k].y(), 1e-6);
    EXPECT_NEAR(v[3 * k + 2] + oz, m.vertices[k].z(), 1e-6);
  }
  std::uint32_t idx[3];
  std::memcpy(idx, b.data() + 8 + hl + 36, 12);
  EXPECT_EQ(idx[0], 0u);
  EXPECT_EQ(idx[2], 2u);
  float attrs[2];
  std::memcpy(attrs, b.data() + 8 + hl + 48, 8);
  EXPECT_EQ(attrs[0], 12.5f);
  EXPECT_TRUE(std::isnan(attrs[1]));
  EXPECT_THROW(cli::console::encodeMesh(m, {{"bad", {1.f, 2.f}}}), InvalidArgument);
}

TEST(ConsoleData, DemDisplayMeshKeepsThePostsItSamples) {
  Dem dem;
  dem.cols = 9, dem.rows = 5, dem.cell_x = dem.cell_y = 0.5, dem.origin_x = 2, dem.origin_y = 10;
  dem.z.resize(45);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 9; ++c) dem.at(r, c) = 0.1 * c + r;
  const TriangleMesh m = cli::console::demDisplayMesh(dem, 2);
  ASSERT_EQ(m.vertices.size(), 15u);  // 5 x 3 posts
  EXPECT_EQ(m.triangles.size(), 2u * 4 * 2);
  for (const Point& p : m.vertices) {
    const int c = static_cast<int>(std::lround((p.x() - dem.centerX(0)) / dem.cell_x));
    const int r = static_cast<int>(std::lround((dem.centerY(0) - p.y()) / dem.cell_y));
    EXPECT_EQ(c % 2, 0);
    EXPECT_EQ(r % 2, 0);
    EXPECT_DOUBLE_EQ(p.z(), dem.at(r, c));
  }
  EXPECT_EQ(cli::console::demDisplayMesh(dem, 1).vertices.size(), 45u);
}

TEST(ConsoleData, CellTermsAreThePlannersForTheOptionsBesideTheFile) {
  test::TempDir dir;
  const terrain::Itm itm = test::randomTerrain(3);
  io::PlyWriteOptions ply;
  ply.double_coordinates = true;
  io::writePly(dir.file("itm_000.ply"), itm.mesh, ply);
  planning::PlannerOptions o;
  o.rover.footprint_radius_m = 0.45;
  o.rover.delta_max_m = 0.05;
  test::writeText(dir.file("planner.json"), nlohmann::json{{"local_planner", report::costOptionsToJson(o)}}.dump());
  cli::console::ItmCosts costs(dir.file("itm_000.ply"), dir.file("planner.json"));
  planning::PlanningContext ctx(itm, o);
  int compared = 0;
  for (int j = 0; j < static_cast<int>(itm.cellCount()); j += 17) {
    const nlohmann::json cell = costs.cell(j);
    EXPECT_EQ(cell["id"], j);
    EXPECT_DOUBLE_EQ(cell["area_m2"].get<double>(), itm.area[static_cast<std::size_t>(j)]);
    EXPECT_EQ(cell["cost_model"]["rover"]["footprint_radius_m"], 0.45);
    for (const auto& move : cell["moves_in"]) {
      const double planner = ctx.cost->edgeCost(move["from"].get<int>(), j);
      if (std::isfinite(planner)) {
        EXPECT_EQ(move["cost"].get<double>(), planner);
        ++compared;
      } else {
        EXPECT_TRUE(move["cost"].is_null());
      }
    }
  }
  EXPECT_GT(compared, 100);
  try {
    costs.cell(static_cast<int>(itm.cellCount()));
    FAIL() << "a face past the end was answered";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.status(), 404);
  }
  const auto& per_m = costs.costPerMetre();
  ASSERT_EQ(per_m.size(), itm.cellCount());
  EXPECT_GT(std::count_if(per_m.begin(), per_m.end(), [](float v) { return std::isfinite(v) && v >= 1; }), 100);

  test::writeText(dir.file("planner.json"), R"({"local_planner": {"cost": "footprint"}})");
  EXPECT_THROW(cli::console::ItmCosts(dir.file("itm_000.ply"), dir.file("planner.json")), ParseError);
}

TEST(ConsoleData, DisplayLodStaysNearTheBudgetAndKeepsAttributes) {
  const terrain::Itm itm = test::heightFieldItm(200, 0.05, [](double x, double y) { return 0.1 * std::sin(x) * std::cos(y); });
  std::vector<std::pair<std::string, std::vector<float>>> attributes = {{"id", {}}};
  for (std::size_t t = 0; t < itm.cellCount(); ++t) attributes[0].second.push_back(static_cast<float>(t));
  const TriangleMesh lod = cli::console::displayLod(itm.mesh, 8000, attributes);
  EXPECT_LE(lod.triangles.size(), 8000u * 11 / 10);
  EXPECT_GE(lod.triangles.size(), 8000u / 2);
  ASSERT_EQ(attributes[0].second.size(), lod.triangles.size());
  for (const Triangle& t : lod.triangles) {
    EXPECT_NE(t[0], t[1]);
    EXPECT_NE(t[1], t[2]);
    EXPECT_NE(t[0], t[2]);
  }
  for (const Point& p : lod.vertices) EXPECT_NEAR(p.z(), 0.1 * std::sin(p.x()) * std::cos(p.y()), 0.01);
  auto small = attributes;
  EXPECT_EQ(cli::console::displayLod(lod, 100000, small).triangles.size(), lod.triangles.size());
}

}  // namespace
}  // namespace itmnav
