// itmnav plan, experiment planning and experiment cost-functions end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "itmnav/experiments/cost_functions.h"
#include "itmnav/experiments/planning_table.h"
#include "itmnav/io/ply.h"
#include "itmnav/terrain/dem_mesh.h"
#include "planning_mesh.h"
#include "test_util.h"

namespace itmnav {
namespace {

using test::runCli;

std::string smallItm(const test::TempDir& dir) {
  // 8 m x 8 m of gentle ground with a hole (unseen terrain) in the middle.
  const terrain::Itm itm = test::heightFieldItm(80, 0.1, [](double x, double y) { return 0.05 * std::sin(x) * std::cos(y); },
                                                [](double x, double y) { return std::hypot(x - 4, y - 4) < 1.0; });
  const std::string path = dir.file("itm.ply");
  io::writePly(path, itm.mesh);
  return path;
}

TEST(PlanCli, WritesThePathJsonWithEveryField) {
  test::TempDir dir;
  const std::string itm = smallItm(dir);
  std::string out;
  ASSERT_EQ(runCli("plan " + itm + " --from 1,4 --to 7,4 --out " + dir.file("p.json"), &out), 0) << out;
  const auto j = nlohmann::json::parse(test::readText(dir.file("p.json")));
  for (const char* key : {"status", "cells", "waypoints", "spline", "length_m", "euclidean_m", "n_points", "n_triangles", "max_slope_deg",
                          "weighted_slope_deg", "cost", "nodes_expanded", "time_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "ok");
  EXPECT_LT(j["n_triangles"].get<int>(), 2 * 80 * 80);  // the hole's triangles are gone
  EXPECT_GT(j["n_triangles"].get<int>(), 2 * 80 * 80 - 2 * 400);
  // Around the 1 m hole, not through it: longer than the 6 m straight line.
  EXPECT_GT(j["length_m"].get<double>(), 6.3);
  EXPECT_NEAR(j["euclidean_m"].get<double>(), 6.0, 0.01);
  for (const auto& p : j["waypoints"]) EXPECT_GT(std::hypot(p[0].get<double>() - 4, p[1].get<double>() - 4), 1.0 + 0.25 - 1e-6);
  // Dijkstra: the same cost.
  ASSERT_EQ(runCli("plan " + itm + " --from 1,4 --to 7,4 --algorithm dijkstra --out " + dir.file("d.json"), &out), 0) << out;
  const auto d = nlohmann::json::parse(test::readText(dir.file("d.json")));
  EXPECT_NEAR(d["cost"].get<double>(), j["cost"].get<double>(), 1e-9 * j["cost"].get<double>());
}

TEST(PlanCli, OffMapAndBadRoverAreClear) {
  test::TempDir dir;
  const std::string itm = smallItm(dir);
  std::string out;
  // A goal off the mesh is a status, not a crash, and still a JSON file.
  ASSERT_EQ(runCli("plan " + itm + " --from 1,4 --to 20,4 --out " + dir.file("p.json"), &out), 4) << out;  // not a success
  EXPECT_EQ(nlohmann::json::parse(test::readText(dir.file("p.json")))["status"], "goal_outside_map");
  // A start in the hole moves to the nearest good cell and says so.
  ASSERT_EQ(runCli("plan " + itm + " --from 4,4 --to 7,4 --out " + dir.file("s.json"), &out), 0) << out;
  const auto s = nlohmann::json::parse(test::readText(dir.file("s.json")));
  EXPECT_EQ(s["status"], "ok");
  EXPECT_TRUE(s["start_snapped"].get<bool>());
  EXPECT_GT(s["start_snap_distance_m"].get<double>(), 1.0);
  // Bad rover files name the file and key; nothing is written.
  test::writeText(dir.file("rover.yaml"), "width_m: 0.5\nwheel_count: 4\n");
  EXPECT_EQ(runCli("plan " + itm + " --from 1,4 --to 7,4 --rover " + dir.file("rover.yaml") + " --out " + dir.file("r.json"), &out), 1);
  EXPECT_NE(out.find("rover.yaml"), std::string::npos) << out;
  EXPECT_NE(out.find("wheel_count"), std::string::npos) << out;
  test::writeText(dir.file("rover2.yaml"), "theta_max_deg: -3\n");
  EXPECT_EQ(runCli("plan " + itm + " --from 1,4 --to 7,4 --rover " + dir.file("rover2.yaml") + " --out " + dir.file("r.json"), &out), 1);
  EXPECT_NE(out.find("theta_max_deg"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

TEST(PlanningExperiments, TableTwoRunsOnAFewScans) {
  experiments::PlanningExperimentOptions o;
  o.scans = 2;
  o.terrain.cell_m = 0.1;
  const auto r = experiments::runPlanningExperiment(o);
  ASSERT_EQ(r["rows"].size(), 2u);
  for (const auto& row : r["rows"]) {
    EXPECT_LE(row["found"].get<int>(), 2);
    if (row["found"].get<int>() == 0) continue;
    // From the requested start: the destinations are drawn at that distance (in xy; 3D adds the height change).
    EXPECT_NEAR(row["euclidean_m"][0].get<double>(), row["distance_m"].get<double>(), 0.3);
    EXPECT_GE(row["length_m"][0].get<double>(), row["euclidean_m"][0].get<double>() - 1e-9);
    EXPECT_GE(row["length_m"][0].get<double>(), row["length_planned_m"][0].get<double>());
    EXPECT_GE(row["length_planned_m"][0].get<double>(), row["euclidean_snapped_m"][0].get<double>() - 1e-9);
  }
  EXPECT_NE(experiments::formatPlanningTable(r).find("5 m (mean)"), std::string::npos);
}

TEST(PlanningExperiments, CostFunctionsOrderSlopeAgainstLength) {
  experiments::CostFunctionsOptions o;
  o.terrain.cell_m = 0.2;
  const auto r = experiments::runCostFunctions(o);
  ASSERT_EQ(r["paths"].size(), 5u);
  const auto& p = r["paths"];
  for (const auto& x : p) ASSERT_EQ(x["status"], "ok") << x["name"];
  // The direct line is the shortest; weighting slope more never makes the path steeper on average.
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_GE(p[k]["length_m"].get<double>(), p[0]["length_m"].get<double>() - 1e-6);
  EXPECT_LE(p[3]["mean_slope_deg"].get<double>(), p[1]["mean_slope_deg"].get<double>() + 1e-9);
}

TEST(DemMesh, CentresBecomeVerticesAndHolesStayHoles) {
  Dem dem;
  dem.cols = 4;
  dem.rows = 3;
  dem.origin_x = 10;
  dem.origin_y = 20;
  dem.z.assign(12, 1.0);
  dem.at(1, 1) = NAN;
  const TriangleMesh m = terrain::demToMesh(dem);
  EXPECT_EQ(m.vertices.size(), 11u);
  // 3 x 2 squares; the four with (1, 1) as a corner are left out: 2 squares, 4 triangles.
  EXPECT_EQ(m.triangles.size(), 4u);
  for (const auto& t : m.triangles) {
    const Vector n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    EXPECT_GT(n.z(), 0);  // counter-clockwise from above
  }
  EXPECT_NEAR(m.vertices[0].x(), 10.5, 1e-12);
  EXPECT_NEAR(m.vertices[0].y(), 19.5, 1e-12);
}

}  // namespace
}  // namespace itmnav
