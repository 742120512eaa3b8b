// itmnav atlas: every verb from the command line, answers as JSON on stdout.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>

#include "test_util.h"

namespace itmnav {
namespace {

using test::runCli;

nlohmann::json lastJson(const std::string& out) {
  const auto start = out.find('{');
  return nlohmann::json::parse(out.substr(start));
}

TEST(AtlasCli, EveryVerbAnswersInJson) {
  test::TempDir dir;
  const std::string db = dir.file("site.db");
  std::string out;
  test::writeText(dir.file("s.csv"), "# grid 2 2\nazimuth_rad,elevation_rad,range_m,intensity,row,col\n"
                                     "0,-0.3,2,0,0,0\n0.1,-0.3,2,0,0,1\n0,-0.4,2,0,1,0\n0.1,-0.4,2,0,1,1\n");
  ASSERT_EQ(runCli("atlas init " + db, &out), 0) << out;
  EXPECT_EQ(lastJson(out)["schema_version"], 2);
  EXPECT_NE(runCli("atlas init " + db, &out), 0);  // never replaced
  ASSERT_EQ(runCli("atlas add " + db + " " + dir.file("s.csv") + " --kind scan --sensor sick360 --pose 10,20,0,0,0,0", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["id"], 1);
  ASSERT_EQ(runCli("atlas add " + db + " " + dir.file("s.csv") + " --kind scan --pose 12,20,0,0,0,90 --by-reference", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["payload_path"], "s.csv");
  ASSERT_EQ(runCli("atlas relate " + db + " 1 2 --pose 2,0,0,0,0,90 --cov 0.01 --source odometry", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["status"], "active");
  ASSERT_EQ(runCli("atlas relate " + db + " 2 1 --pose 0,2,0,0,0,-90 --cov 0.01,0.01,0.01,0.001,0.001,0.001 --source icp", &out), 0) << out;
  ASSERT_EQ(runCli("atlas pose " + db + " 2", &out), 0) << out;
  const auto pose = lastJson(out);
  EXPECT_EQ(pose["anchor"], 1);
  EXPECT_NEAR(pose["pose"]["xyz"][0].get<double>(), 2, 1e-9);
  EXPECT_NEAR(pose["pose"]["roll_pitch_yaw_deg"][2].get<double>(), 90, 1e-9);
  ASSERT_EQ(runCli("atlas chain " + db + " 1 2", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"], (nlohmann::json{1, 2}));
  ASSERT_EQ(runCli("atlas query " + db + " --covering 11.85,20.05", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"].size(), 1u);
  ASSERT_EQ(runCli("atlas query " + db + " --kind scan", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"].size(), 2u);
  test::writeText(dir.file("p.json"), R"({"waypoints": [[0, 0, 0], [11, 20, 0]]})");
  ASSERT_EQ(runCli("atlas query " + db + " --near-path " + dir.file("p.json") + " --within 1", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"].size(), 1u);
  ASSERT_EQ(runCli("atlas export " + db + " 1 --out " + dir.file("back.csv"), &out), 0) << out;
  EXPECT_EQ(test::readText(dir.file("back.csv")), test::readText(dir.file("s.csv")));
  ASSERT_EQ(runCli("atlas show " + db, &out), 0) << out;
  EXPECT_EQ(lastJson(out)["relations"].size(), 2u);
  EXPECT_GT(lastJson(out)["relations"][0]["time"].get<double>(), 1.7e9);  // now, unless --time says otherwise
  // Filters, alone or with a place; policies; the full check.
  ASSERT_EQ(runCli("atlas query " + db + " --sensor sick360", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"].size(), 1u);
  ASSERT_EQ(runCli("atlas query " + db + " --covering 11.85,20.05 --sensor other", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"].size(), 0u);
  ASSERT_EQ(runCli("atlas query " + db + " --time-max 0", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"].size(), 2u);
  ASSERT_EQ(runCli("atlas relate " + db + " 1 2 --pose 3,0,0,0,0,90 --cov 1 --source operator", &out), 0) << out;
  ASSERT_EQ(runCli("atlas relate " + db + " 2 1 --pose 0,3,0,0,0,-90 --cov 1 --source icp --fitness 0.9 --inlier-rmse 0.02 --time 5", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["fitness"], 0.9);
  EXPECT_EQ(lastJson(out)["time"], 5.0);
  ASSERT_EQ(runCli("atlas query " + db + " --linked-to 1", &out), 0) << out;
  EXPECT_EQ(lastJson(out)["maps"].size(), 1u);
  EXPECT_EQ(lastJson(out)["maps"][0]["id"], 2);
  ASSERT_EQ(runCli("atlas pose " + db + " 2 --prefer operator", &out), 0) << out;
  EXPECT_NEAR(lastJson(out)["pose"]["xyz"][0].get<double>(), 3, 1e-9);
  EXPECT_EQ(lastJson(out)["policy"], "prefer=operator;fuse");
  ASSERT_EQ(runCli("atlas chain " + db + " 1 2 --select newest", &out), 0) << out;
  EXPECT_NEAR(lastJson(out)["relation"]["xyz"][0].get<double>(), 3, 1e-9);
  ASSERT_EQ(runCli("atlas check " + db, &out), 0) << out;
  EXPECT_EQ(lastJson(out)["integrity"], "ok");
  EXPECT_EQ(runCli("atlas query " + db, &out), 2) << out;  // no criterion
  EXPECT_EQ(runCli("atlas chain " + db + " 1 2 --select best", &out), 2) << out;
  // Bad input: a map that is not there, a covariance that is no covariance, a changed payload.
  EXPECT_EQ(runCli("atlas relate " + db + " 1 7 --pose 0,0,0,0,0,0 --cov 1 --source operator", &out), 1) << out;
  EXPECT_EQ(runCli("atlas relate " + db + " 1 2 --pose 0,0,0,0,0,0 --cov -1 --source operator", &out), 2) << out;
  test::writeText(dir.file("s.csv"), "edited\n");
  EXPECT_EQ(runCli("atlas export " + db + " 2 --out " + dir.file("x.csv"), &out), 1) << out;
  EXPECT_NE(out.find("SHA-256"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.csv")));
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(AtlasCli, AMissionRecordsEveryScanItsItmAndTheOdometryBetweenThem) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::runCli("terrain --preset met --seed 2 --out " + dir.file("w"), &out), 0) << out;
  const std::string db = dir.file("site.db");
  const int rc = test::runCli("mission --world " + dir.file("w") + " --from 5,8 --to 20,9 --out " + dir.file("m") + " --atlas " + db + " --localization odometry", &out);
  ASSERT_TRUE(rc == 0 || rc == 4) << out;
  std::vector<nlohmann::json> legs;
  {
    std::ifstream in(dir.file("m/legs.jsonl"));
    for (std::string line; std::getline(in, line);) legs.push_back(nlohmann::json::parse(line));
  }
  ASSERT_GE(legs.size(), 2u);
  ASSERT_EQ(test::runCli("atlas show " + db, &out), 0) << out;
  const auto shown = nlohmann::json::parse(out.substr(out.find('{')));
  EXPECT_EQ(shown["maps"].size(), 1 + 2 * legs.size());       // the site, then an ITM and its scan per leg
  EXPECT_EQ(shown["relations"].size(), 2 * legs.size());      // scan->ITM per leg, site->first, odometry between
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const long long itm_id = 2 + 2 * static_cast<long long>(k);
    EXPECT_EQ(shown["maps"][itm_id - 1]["kind"], "itm");
    EXPECT_EQ(shown["maps"][itm_id]["kind"], "scan");
    EXPECT_EQ(shown["maps"][itm_id - 1]["metadata"]["leg"], k);
    EXPECT_GT(shown["maps"][itm_id - 1]["footprint"]["vertices"].get<int>(), 3) << "leg " << k;
    ASSERT_EQ(test::runCli("atlas pose " + db + " " + std::to_string(itm_id), &out), 0) << out;
    const auto pose = nlohmann::json::parse(out.substr(out.find('{')))["pose"]["xyz"];
    const auto& est = legs[k]["start_estimate"];
    // The sensor sits on a mast a few centimetres off the body's origin.
    EXPECT_NEAR(pose[0].get<double>(), est[0].get<double>(), 0.3) << "leg " << k;
    EXPECT_NEAR(pose[1].get<double>(), est[1].get<double>(), 0.3) << "leg " << k;
  }
  // Where the rover stood at the second scan, the Atlas has its ITM (footprint test included).
  const auto& est = legs[1]["start_estimate"];
  ASSERT_EQ(test::runCli("atlas query " + db + " --kind itm --covering " + std::to_string(est[0].get<double>() + 3) + "," +
                             std::to_string(est[1].get<double>()), &out), 0) << out;
  EXPECT_GE(nlohmann::json::parse(out.substr(out.find('{')))["maps"].size(), 1u) << out;
  // A second mission into the same Atlas: the same site, more maps.
  ASSERT_TRUE(test::runCli("mission --world " + dir.file("w") + " --from 5,8 --to 12,9 --out " + dir.file("m2") + " --atlas " + db, &out) <= 4) << out;
  ASSERT_EQ(test::runCli("atlas query " + db + " --kind site", &out), 0) << out;
  EXPECT_EQ(nlohmann::json::parse(out.substr(out.find('{')))["maps"].size(), 1u);
  ASSERT_EQ(test::runCli("atlas check " + db, &out), 0) << out;
}

}  // namespace
}  // namespace itmnav
