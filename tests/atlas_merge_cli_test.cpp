// itmnav atlas merge: registered scans of an Atlas merged into one ITM (paper Fig. 14).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

#include "itmnav/io/ply.h"
#include "itmnav/io/scan_io.h"
#include "test_util.h"

namespace itmnav {
namespace {

using test::runCli;

nlohmann::json lastJson(const std::string& out) { return nlohmann::json::parse(out.substr(out.find('{'))); }

/// Two scans of a 1 m box on flat ground from 4 m either side, written as A.pscan and B.pscan,
/// and an Atlas holding them (maps 1 and 2) related by their true relative pose.
void makeAtlas(const test::TempDir& dir) {
  const test::BoxScanPair scans = test::boxScansFromEitherSide();
  io::writeScan(dir.file("A.pscan"), scans.a);
  io::writeScan(dir.file("B.pscan"), scans.b);
  const std::string db = dir.file("site.db");
  std::string out;
  ASSERT_EQ(runCli("atlas init " + db, &out), 0) << out;
  ASSERT_EQ(runCli("atlas add " + db + " " + dir.file("A.pscan") + " --kind scan --sensor sick360", &out), 0) << out;
  ASSERT_EQ(runCli("atlas add " + db + " " + dir.file("B.pscan") + " --kind scan --sensor sick360", &out), 0) << out;
  ASSERT_EQ(runCli("atlas relate " + db + " 1 2 --pose 8,0,0,0,0,180 --cov 1e-6 --source icp", &out), 0) << out;
}

TEST(AtlasMergeCli, TwoScansBecomeOneItmWithEachVertexsMapAndLessShadow) {
  test::TempDir dir;
  makeAtlas(dir);
  const std::string db = dir.file("site.db");
  std::string out;
  ASSERT_EQ(runCli("atlas merge " + db + " 1 2 --out " + dir.file("m.ply") + " --report " + dir.file("r.json") + " --radius 6", &out), 0) << out;
  const nlohmann::json r = lastJson(out);
  EXPECT_EQ(r, nlohmann::json::parse(test::readText(dir.file("r.json"))));
  EXPECT_EQ(r["frame"], "site");
  ASSERT_EQ(r["maps"].size(), 2u);
  EXPECT_EQ(r["maps"][1]["id"], 2);
  EXPECT_NEAR(r["maps"][1]["pose"]["xyz"][0].get<double>(), 8, 1e-9);
  const double before = r["shadow_area_m2"]["before"].get<double>(), after = r["shadow_area_m2"]["after"].get<double>();
  EXPECT_GT(before, 2.0);
  EXPECT_LT(after, 0.6 * before);
  EXPECT_EQ(r["shadow_area_m2"]["around_map"], 1);
  EXPECT_EQ(r["unseen_surface_m2"].get<double>(), 0.0);
  EXPECT_LE(r["max_error_m"].get<double>(), r["max_error_bound_m"].get<double>());
  for (const char* k : {"points", "points_inserted", "triangles_dropped_unseen", "triangles", "vertices", "time_ms", "merge_time_ms", "bound"})
    EXPECT_TRUE(r.contains(k)) << k;

  const TriangleMesh m = io::readPly(dir.file("m.ply"));
  EXPECT_EQ(m.triangles.size(), r["triangles"].get<std::size_t>());
  ASSERT_TRUE(m.vertex_attributes.count("map_id"));
  const std::set<double> ids(m.vertex_attributes.at("map_id").values.begin(), m.vertex_attributes.at("map_id").values.end());
  EXPECT_EQ(ids, (std::set<double>{1, 2}));
  // Site frame: A's sensor is the origin, so the box lies 4 m ahead of it in x, B's side of it beyond.
  Bounds b;
  for (const Point& p : m.vertices) b.add(p);
  EXPECT_GT(b.max.x(), 12);
  EXPECT_LT(b.min.x(), -6);
}

TEST(AtlasMergeCli, RefusesWhatItCannotMergeAndLeavesTheAtlasAsItWas) {
  test::TempDir dir;
  makeAtlas(dir);
  const std::string db = dir.file("site.db");
  std::string out;
  test::writeText(dir.file("d.asc"), "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n0 0\n0 0\n");
  ASSERT_EQ(runCli("atlas add " + db + " " + dir.file("A.pscan") + " --kind scan", &out), 0) << out;  // map 3: not related
  ASSERT_EQ(runCli("atlas add " + db + " " + dir.file("d.asc") + " --kind dem", &out), 0) << out;     // map 4
  ASSERT_EQ(runCli("atlas relate " + db + " 1 4 --pose 0,0,0,0,0,0 --cov 1e-6 --source operator", &out), 0) << out;
  const std::string before = test::readText(db);
  const std::string ply = dir.file("m.ply");

  EXPECT_NE(runCli("atlas merge " + db + " 1 3 --out " + ply, &out), 0);
  EXPECT_NE(out.find("map 3"), std::string::npos) << out;
  EXPECT_NE(out.find("no chain of relations"), std::string::npos) << out;
  EXPECT_NE(runCli("atlas merge " + db + " 1 4 --out " + ply, &out), 0);
  EXPECT_NE(out.find("map 4 is a 'dem' map: expected a scan or an itm"), std::string::npos) << out;
  EXPECT_NE(runCli("atlas merge " + db + " 1 9 --out " + ply, &out), 0);
  EXPECT_NE(out.find("9"), std::string::npos) << out;
  EXPECT_NE(runCli("atlas merge " + db + " 1 1 --out " + ply, &out), 0);
  EXPECT_NE(out.find("listed twice"), std::string::npos) << out;
  EXPECT_NE(runCli("atlas merge " + db + " 1 --out " + ply, &out), 0);  // one map is no merge
  EXPECT_NE(runCli("atlas merge " + db + " 1 2 --out " + db, &out), 0);
  EXPECT_NE(out.find("--out"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(ply));
  EXPECT_EQ(test::readText(db), before);
}

}  // namespace
}  // namespace itmnav
