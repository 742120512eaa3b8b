// The CLI end to end: subcommands, errors as one clear line and a non-zero exit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_util.h"

namespace itmnav {
namespace {

using test::runCli;

TEST(Cli, VersionAndHelp) {
  std::string out;
  EXPECT_EQ(runCli("--version", &out), 0);
  EXPECT_NE(out.find("itmnav"), std::string::npos);
  for (const char* sub : {"demo", "terrain", "scan", "info", "mesh", "plan"}) {
    EXPECT_EQ(runCli(std::string(sub) + " --help", &out), 0) << sub;
    EXPECT_NE(out.find("--"), std::string::npos) << sub;
  }
}

TEST(Cli, TerrainScanInfo) {
  test::TempDir dir;
  test::writeText(dir.file("cfg.yaml"), "terrain:\n  cell_m: 0.1\nlidar:\n  azimuth_step_deg: 1.0\n");
  std::string out;
  ASSERT_EQ(runCli("--config " + dir.file("cfg.yaml") + " terrain --preset met --seed 4 --out " + dir.file("w"), &out), 0) << out;
  ASSERT_EQ(runCli("--config " + dir.file("cfg.yaml") + " scan --world " + dir.file("w") +
                       " --sensor sick360 --at 20,15,90 --out " + dir.file("s.pscan"), &out), 0) << out;
  ASSERT_EQ(runCli("info " + dir.file("s.pscan") + " 2>/dev/null", &out), 0) << out;
  const auto j = nlohmann::json::parse(out.substr(out.find('{')));
  EXPECT_EQ(j["kind"], "scan");
  EXPECT_EQ(j["cols"], 360);  // azimuth_step_deg from the config
  EXPECT_GT(j["returns"].get<int>(), 10000);
  ASSERT_EQ(runCli("scan --world " + dir.file("w") + " --sensor ilris3d --at 5,15 --out " + dir.file("s.ply"), &out), 0) << out;
  ASSERT_EQ(runCli("info " + dir.file("w/global_dem.tif"), &out), 0) << out;
  EXPECT_NE(out.find("\"dem\""), std::string::npos);
}

TEST(Cli, BadInputIsOneLineAndNonZero) {
  test::TempDir dir;
  test::writeText(dir.file("bad.csv"), "azimuth_rad,elevation_rad,range_m,intensity,row,col\n0,0,-3,0,-1,-1\n");
  std::string out;
  EXPECT_EQ(runCli("info " + dir.file("bad.csv"), &out), 1);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_NE(out.find("bad.csv:2"), std::string::npos) << out;
  EXPECT_NE(out.find("range_m"), std::string::npos) << out;

  test::writeText(dir.file("cfg.yaml"), "terrain:\n  cell_size: 0.1\n");
  EXPECT_EQ(runCli("--config " + dir.file("cfg.yaml") + " terrain --out " + dir.file("w"), &out), 1);
  EXPECT_NE(out.find("terrain.cell_size"), std::string::npos) << out;

  EXPECT_NE(runCli("scan --world " + dir.file("nowhere") + " --at 1,2 --out " + dir.file("s.csv"), &out), 0);
  EXPECT_NE(runCli("scan --world " + dir.file("nowhere") + " --at 1,x --out " + dir.file("s.csv"), &out), 0);
  EXPECT_NE(out.find("--at"), std::string::npos) << out;
}

TEST(Cli, ConfigReachesTheExecutiveTheSimulatorAndThePlanner) {
  test::TempDir dir;
  std::string out;
  // rover_sim and odometry reach the odometry experiment: a noise-free rover has no drift.
  test::writeText(dir.file("exact.yaml"), "rover_sim:\n  noise_free: true\nodometry:\n  compass_at_rest: true\n");
  ASSERT_EQ(runCli("--config " + dir.file("exact.yaml") + " experiment odometry --runs 2 --seed 3 --out " + dir.file("o.json"), &out), 0)
      << out;
  const auto o = nlohmann::json::parse(test::readText(dir.file("o.json")));
  EXPECT_LT(o["error_pct_mean"].get<double>(), 0.2) << out;
  ASSERT_EQ(runCli("experiment odometry --runs 2 --seed 3 --out " + dir.file("o2.json"), &out), 0) << out;
  EXPECT_GT(nlohmann::json::parse(test::readText(dir.file("o2.json")))["error_pct_mean"].get<double>(),
            o["error_pct_mean"].get<double>());
  // mission reaches the executive: one scan only, so an over-the-horizon goal is not reached.
  test::writeText(dir.file("w.yaml"), "terrain:\n  cell_m: 0.2\n");
  ASSERT_EQ(runCli("--config " + dir.file("w.yaml") + " terrain --preset met --seed 4 --out " + dir.file("w"), &out), 0) << out;
  test::writeText(dir.file("one.yaml"), "mission:\n  max_legs: 1\ncontroller:\n  max_speed: 0.3\n");
  EXPECT_EQ(runCli("--config " + dir.file("one.yaml") + " mission --world " + dir.file("w") + " --from 2,27 --to 57,3 --out " +
                       dir.file("m"), &out), 4) << out;
  const auto m = nlohmann::json::parse(test::readText(dir.file("m/mission.json")));
  EXPECT_EQ(m["n_scans"], 1);
  EXPECT_EQ(m["outcome_code"], "leg_limit");
  // Wrong types, unknown names and out-of-range rovers name the file and the key.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"controller:\n  max_speed: fast\n", "controller.max_speed"},
      {"planner:\n  smoothing: wiggly\n", "planner.smoothing"},
      {"rover_sim:\n  slipperiness: 1\n", "rover_sim.slipperiness"},
      {"odometry_noise:\n  sigma_along: [1]\n", "odometry_noise.sigma_along"},
      {"mission:\n  keep_itms: maybe\n", "mission.keep_itms"},
      {"rover:\n  theta_max_deg: 95\n", "theta_max_deg"},
      {"navigation:\n  x: 1\n", "unknown section 'navigation'"}};
  for (const auto& [yaml, key] : bad) {
    test::writeText(dir.file("bad.yaml"), yaml);
    EXPECT_EQ(runCli("--config " + dir.file("bad.yaml") + " mission --world " + dir.file("w") + " --from 2,27 --to 57,3 --out " +
                         dir.file("m2"), &out), 1) << yaml;
    EXPECT_NE(out.find(key), std::string::npos) << out;
    EXPECT_NE(out.find("bad.yaml"), std::string::npos) << out;
  }
}

TEST(Cli, ScanOutsideWorldKeepsExistingOutput) {
  test::TempDir dir;
  test::writeText(dir.file("cfg.yaml"), "terrain:\n  cell_m: 0.2\n");
  std::string out;
  ASSERT_EQ(runCli("--config " + dir.file("cfg.yaml") + " terrain --out " + dir.file("w"), &out), 0) << out;
  test::writeText(dir.file("s.csv"), "precious");
  EXPECT_EQ(runCli("scan --world " + dir.file("w") + " --at 500,500 --out " + dir.file("s.csv"), &out), 1);
  EXPECT_NE(out.find("outside the world"), std::string::npos) << out;
  EXPECT_EQ(test::readText(dir.file("s.csv")), "precious");
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(Cli, MeshWritesItmAndReport) {
  const std::string scan = test::sharedData("mrpt-vlp16-single-rotation/vlp16_scan.polar.csv");
  if (scan.empty()) GTEST_SKIP() << "../shared/data/mrpt-vlp16-single-rotation is absent";
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::runCli("mesh " + scan + " --out " + dir.file("itm.ply") + " --report " + dir.file("r.json") +
                             " --filtered-out " + dir.file("f.ply") + " --target-ratio 0.9 --max-error 0.02 --frame world", &out), 0) << out;
  const auto r = nlohmann::json::parse(test::readText(dir.file("r.json")));
  for (const char* key : {"input_points", "triangles_delaunay", "removed_by_filter", "triangles_filtered", "vertices_out",
                          "triangles_out", "decimation_ratio_points", "decimation_ratio_triangles", "max_error_m",
                          "max_error_reverse_m", "timings_ms"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  for (const char* key : {"range_ratio", "perimeter", "incidence"}) EXPECT_TRUE(r["removed_by_filter"].contains(key)) << key;
  for (const char* key : {"triangulate", "filter", "decimate", "total"}) EXPECT_TRUE(r["timings_ms"].contains(key)) << key;
  EXPECT_EQ(r["input_points"], 22591);
  EXPECT_LE(r["max_error_m"].get<double>(), 0.02 + 1e-6);
  EXPECT_GT(r["max_error_m"].get<double>(), 0.0);
  EXPECT_FALSE(r.contains("verified_max_error_m"));  // the independent check is opt-in
  EXPECT_FALSE(r["timings_ms"].contains("verify"));
  ASSERT_EQ(test::runCli("mesh " + scan + " --out " + dir.file("itm2.ply") + " --report " + dir.file("v.json") +
                             " --target-ratio 0.9 --max-error 0.02 --verify", &out), 0) << out;
  const auto v = nlohmann::json::parse(test::readText(dir.file("v.json")));
  EXPECT_EQ(v["triangles_out"], r["triangles_out"]);  // --verify measures, it does not change the ITM
  EXPECT_GT(v["reverse_samples"].get<double>(), 0);
  EXPECT_LE(v["verified_max_error_m"].get<double>(), 0.02 + 1e-6);
  EXPECT_LE(v["verified_max_error_reverse_m"].get<double>(), 0.02 + 1e-6);
  // The construction's own figure never claims less than an exact point-to-ITM distance finds.
  EXPECT_GE(v["max_error_m"].get<double>() + 1e-9, v["verified_max_error_m"].get<double>());
  EXPECT_TRUE(v["timings_ms"].contains("verify"));
  ASSERT_EQ(test::runCli("info " + dir.file("itm.ply"), &out), 0) << out;
  EXPECT_NE(out.find("slope_deg"), std::string::npos);
  EXPECT_EQ(test::runCli("mesh " + dir.file("missing.csv") + " --out " + dir.file("x.ply"), &out), 1);
}

}  // namespace
}  // namespace itmnav
