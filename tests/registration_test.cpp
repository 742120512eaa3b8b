// Scan matching (issue 18, first part): point-to-plane ICP recovers known motions, is
// deterministic, flags what the geometry cannot constrain, and `itmnav register` on two scans
// of an emulated Mars world.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>
#include <fstream>
#include <random>
#include <tuple>

#include "itmnav/core/geometry.h"
#include "itmnav/experiments/registration_experiment.h"
#include "itmnav/navigation/mission.h"
#include "itmnav/navigation/scan_localizer.h"
#include "itmnav/registration/icp.h"
#include "test_util.h"

namespace itmnav::registration {
namespace {

std::vector<Point> surface(std::function<double(double, double)> z, int n = 20000, double half = 5, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng);
    pts.emplace_back(x, y, z(x, y));
  }
  return pts;
}

std::vector<Point> moved(const std::vector<Point>& pts, const Pose& t) {
  std::vector<Point> out;
  for (const Point& p : pts) out.push_back(t * p);
  return out;
}

TEST(Icp, RecoversAKnownMotionOnRollingGroundAndIsDeterministic) {
  const auto ground = surface([](double x, double y) { return 0.4 * std::sin(x) + 0.3 * std::cos(1.3 * y) + 0.05 * x * y; });
  const OrientedCloud target = withNormals(ground, Point(0, 0, 5));
  const Pose truth = makePose(Point(0.3, -0.2, 0.05), 4 * kDegree, 1 * kDegree);
  const std::vector<Point> source = moved(ground, truth.inverse());  // the same ground seen from elsewhere
  const IcpResult r = pointToPlaneIcp(source, target, Pose::Identity());
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.degenerate) << r.condition_number;
  EXPECT_NEAR((r.transform.translation() - truth.translation()).norm(), 0, 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(r.transform.linear().transpose() * truth.linear()).angle(), 0, 1e-7);
  EXPECT_GT(r.fitness, 0.95);
  const IcpResult again = pointToPlaneIcp(source, target, Pose::Identity());
  EXPECT_TRUE((again.transform.matrix().array() == r.transform.matrix().array()).all());
  EXPECT_TRUE((again.covariance.array() == r.covariance.array()).all());
}

// withNormals keeps its kd-tree with the cloud for the ICP: the answer is the same as without it,
// and a cloud whose points were changed afterwards is searched as it is, never as the tree was.
TEST(Icp, TheTreeKeptWithACloudGivesTheSameAnswerAndIsNotUsedOncePointsChange) {
  const auto ground = surface([](double x, double y) { return 0.4 * std::sin(x) + 0.3 * std::cos(1.3 * y) + 0.05 * x * y; }, 5000);
  const OrientedCloud target = withNormals(ground, Point(0, 0, 5));
  ASSERT_NE(target.index, nullptr);
  const Pose truth = makePose(Point(0.3, -0.2, 0.05), 4 * kDegree, 1 * kDegree);
  const std::vector<Point> source = moved(ground, truth.inverse());
  const OrientedCloud bare{target.points, target.normals, nullptr};
  const IcpResult with_tree = pointToPlaneIcp(source, target), without = pointToPlaneIcp(source, bare);
  EXPECT_TRUE((with_tree.transform.matrix().array() == without.transform.matrix().array()).all());
  EXPECT_EQ(with_tree.correspondences, without.correspondences);
  OrientedCloud lifted = target;  // the same tree, points moved up 0.2 m in place
  for (Point& p : lifted.points) p.z() += 0.2;
  const OrientedCloud lifted_bare{lifted.points, lifted.normals, nullptr};
  const IcpResult a = pointToPlaneIcp(source, lifted), b = pointToPlaneIcp(source, lifted_bare);
  EXPECT_TRUE((a.transform.matrix().array() == b.transform.matrix().array()).all());
  EXPECT_NEAR(a.transform.translation().z() - with_tree.transform.translation().z(), 0.2, 1e-6);
}

// The matches walk the normals' k-NN graph (withNormals keeps it with the tree): a walk that
// cannot prove its nearest point searches the tree. Where the walk is hardest -- islands of
// ground with gaps between them, of very different densities, seen by a source sampled apart
// from the target, from far off -- the answer is bit for bit the one of the tree alone; and a
// cloud of fewer points than neighbours (every point is every point's neighbour) as well.
TEST(Icp, TheGraphWalkFindsTheNearestPointsTheTreeFinds) {
  const auto z = [](double x, double y) { return 0.4 * std::sin(x) + 0.3 * std::cos(1.3 * y) + 0.05 * x * y; };
  std::vector<Point> ground, seen;
  for (int island = 0; island < 4; ++island) {
    const double cx = 3.0 * island - 4.5, half = 1.0;
    for (auto [cloud, seed, n] : {std::tuple{&ground, 10u + island, 400 + 900 * island}, {&seen, 20u + island, 300 + 500 * island}}) {
      for (Point p : surface(z, n, half, seed)) {
        p.x() += cx;
        p.z() = z(p.x(), p.y());
        cloud->push_back(p);
      }
    }
  }
  const OrientedCloud target = withNormals(ground, Point(0, 0, 5));
  const OrientedCloud bare{target.points, target.normals, nullptr};
  for (const Pose& truth : {makePose(Point(0.3, -0.2, 0.05), 4 * kDegree, 1 * kDegree), makePose(Point(-0.8, 0.6, 0.2), -9 * kDegree)}) {
    const std::vector<Point> source = moved(seen, truth.inverse());
    IcpOptions o;
    o.max_distance_m = 1.5;
    const IcpResult walked = pointToPlaneIcp(source, target, Pose::Identity(), o), searched = pointToPlaneIcp(source, bare, Pose::Identity(), o);
    EXPECT_TRUE((walked.transform.matrix().array() == searched.transform.matrix().array()).all());
    EXPECT_TRUE((walked.covariance.array() == searched.covariance.array()).all());
    EXPECT_EQ(walked.correspondences, searched.correspondences);
    EXPECT_EQ(walked.iterations, searched.iterations);
  }
  // Neighbourhoods too large to walk (the graph is not kept): the tree alone, the same answer.
  const OrientedCloud wide = withNormals(ground, Point(0, 0, 5), 40);
  const OrientedCloud wide_bare{wide.points, wide.normals, nullptr};
  const std::vector<Point> seen_moved = moved(seen, makePose(Point(0.1, 0.1, 0), 2 * kDegree));
  const IcpResult w = pointToPlaneIcp(seen_moved, wide), wb = pointToPlaneIcp(seen_moved, wide_bare);
  EXPECT_TRUE((w.transform.matrix().array() == wb.transform.matrix().array()).all());
  const std::vector<Point> few(ground.begin(), ground.begin() + 9);
  const OrientedCloud small = withNormals(few, Point(0, 0, 5), 12);
  const OrientedCloud small_bare{small.points, small.normals, nullptr};
  const std::vector<Point> near = moved(few, makePose(Point(0.02, 0.01, 0), 0.5 * kDegree));
  const IcpResult a = pointToPlaneIcp(near, small), b = pointToPlaneIcp(near, small_bare);
  EXPECT_TRUE((a.transform.matrix().array() == b.transform.matrix().array()).all());
}

TEST(Icp, PointToTriangleMatchesACoarseItmExactlyWhereItsVertexNormalsCannot) {
  // A coarse ITM of rolling ground (1 m cells, 200 triangles), and a dense cloud lying on its
  // triangles, seen from elsewhere: point to triangle finds the motion to round-off; the
  // vertices' tangent planes, which the points between them do not lie on, miss it.
  const auto z = [](double x, double y) { return 0.4 * std::sin(x) + 0.3 * std::cos(1.3 * y) + 0.05 * x * y; };
  TriangleMesh itm;
  const int n = 10;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) itm.vertices.emplace_back(i - 5.0, j - 5.0, z(i - 5.0, j - 5.0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      itm.triangles.push_back({a, a + 1, a + n + 2});
      itm.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point> on_mesh;
  for (int k = 0; k < 20000; ++k) {
    const Triangle& t = itm.triangles[static_cast<std::size_t>(k) % itm.triangles.size()];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    on_mesh.push_back(itm.vertices[t[0]] + a * (itm.vertices[t[1]] - itm.vertices[t[0]]) + b * (itm.vertices[t[2]] - itm.vertices[t[0]]));
  }
  const Pose truth = makePose(Point(0.2, -0.15, 0.04), 3 * kDegree, 1 * kDegree);
  const std::vector<Point> source = moved(on_mesh, truth.inverse());
  const IcpResult r = pointToTriangleIcp(source, itm, Pose::Identity());
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.degenerate) << r.condition_number;
  const double error = (r.transform.translation() - truth.translation()).norm();
  EXPECT_LT(error, 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(r.transform.linear().transpose() * truth.linear()).angle(), 1e-6);
  EXPECT_GT(r.fitness, 0.99);
  EXPECT_LT(r.inlier_rmse_m, 1e-6);
  const IcpResult again = pointToTriangleIcp(source, itm, Pose::Identity());
  EXPECT_TRUE((again.transform.matrix().array() == r.transform.matrix().array()).all());  // deterministic
  const IcpResult vertices = pointToPlaneIcp(source, meshCloud(itm), Pose::Identity());
  EXPECT_GT((vertices.transform.translation() - truth.translation()).norm(), 100 * std::max(error, 1e-9));
  EXPECT_GT(vertices.inlier_rmse_m, 1e-3);
}

TEST(ScanLocalization, AGlobalMapWithReliefPlacesTheScanAndAFlatOneIsRefused) {
  // matchGlobal registers a scan (sensor frame) onto a global map in the world frame, point to
  // triangle, from the estimate: on ground with relief at the map's own scale it finds the
  // sensor's true pose; on a plane it leaves x, y and yaw free and is refused, odometry standing.
  auto grid = [](const std::function<double(double, double)>& z) {
    TriangleMesh m;
    const int n = 30;  // 1 m cells over 30 m
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.vertices.emplace_back(i, j, z(i, j));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i;
        m.triangles.push_back({a, a + 1, a + n + 2});
        m.triangles.push_back({a, a + n + 2, a + n + 1});
      }
    return m;
  };
  const Pose sensor = makePose(Point(15, 14, 1.2), 20 * kDegree);
  PoseWithCovariance guess{sensor * makePose(Point(0.3, -0.2, 0.05), 2 * kDegree), Matrix6::Identity() * 0.05};
  for (const bool relief : {true, false}) {
    const auto z = [relief](double x, double y) { return relief ? 1.5 * std::sin(0.4 * x) + 1.2 * std::cos(0.5 * y) + 0.04 * x * y : 0.0; };
    const TriangleMesh world = grid(z);
    std::vector<Point> points;  // the ground within 10 m, as the sensor sees it
    for (double x = 5.2; x < 25; x += 0.11)
      for (double y = 4.3; y < 24; y += 0.13) points.push_back(sensor.inverse() * Point(x, y, 0));
    for (Point& p : points) {  // onto the map's surface: its own triangles
      Point w = sensor * p;
      const double fx = w.x() - std::floor(w.x()), fy = w.y() - std::floor(w.y());
      const double x0 = std::floor(w.x()), y0 = std::floor(w.y());
      const double z00 = z(x0, y0), z10 = z(x0 + 1, y0), z01 = z(x0, y0 + 1), z11 = z(x0 + 1, y0 + 1);
      w.z() = fx >= fy ? z00 + fx * (z10 - z00) + fy * (z11 - z10) : z00 + fy * (z01 - z00) + fx * (z11 - z01);
      p = sensor.inverse() * w;
    }
    navigation::ScanLocalizer localizer;
    EXPECT_FALSE(localizer.matchGlobal(points, guess).tried);  // no global map yet
    localizer.setGlobalMap(world);
    const navigation::ScanMatch m = localizer.matchGlobal(points, guess);
    ASSERT_TRUE(m.tried);
    if (relief) {
      EXPECT_TRUE(m.accepted) << m.verdict;
      // From 0.36 m and 2 degrees off to within a millimetre (the 0.4 m voxels' centroids lie a
      // fraction of a millimetre off the curved ground: 0.18 mm here).
      EXPECT_LT((m.relative.pose.translation() - sensor.translation()).norm(), 1e-3) << m.verdict;
    } else {
      EXPECT_FALSE(m.accepted);
      EXPECT_NE(m.verdict.find("degenerate"), std::string::npos) << m.verdict;
    }
  }
  EXPECT_EQ(navigation::parseLocalization("scans+global"), navigation::Localization::scans_global);
  EXPECT_STREQ(navigation::localizationName(navigation::Localization::scans_global), "scans+global");
}

TEST(Icp, APlaneIsDegenerateInTheThreeDirectionsItLeavesFree) {
  const auto plane = surface([](double, double) { return 0.0; });
  const OrientedCloud target = withNormals(plane, Point(0, 0, 5));
  const IcpResult r = pointToPlaneIcp(moved(plane, makePose(Point(0.2, 0.1, 0.05), 0.02)), target, Pose::Identity());
  EXPECT_TRUE(r.degenerate);
  ASSERT_EQ(r.degenerate_directions.size(), 3u);  // x, y and yaw
  for (const Tangent6& d : r.degenerate_directions) EXPECT_NEAR(std::hypot(d(2), std::hypot(d(3), d(4))), 0, 1e-6) << d.transpose();
  EXPECT_NEAR(r.transform.translation().z(), -0.05, 1e-6);  // what a plane does fix, it fixes
}

TEST(Icp, ACorridorIsDegenerateAlongItsAxis) {
  // A floor and two walls along x: nothing fixes x.
  std::vector<Point> corridor;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> along(-10, 10), across(-1, 1), up(0, 2);
  for (int i = 0; i < 20000; ++i) {
    const int face = i % 3;
    if (face == 0) corridor.emplace_back(along(rng), across(rng), 0);
    else corridor.emplace_back(along(rng), face == 1 ? -1.0 : 1.0, up(rng));
  }
  const OrientedCloud target = withNormals(corridor, Point(0, 0, 1));
  const IcpResult r = pointToPlaneIcp(moved(corridor, makePose(Point(0.1, 0.05, 0.02), 0.01)), target, Pose::Identity());
  EXPECT_TRUE(r.degenerate) << r.condition_number << " " << r.min_eigenvalue << " fit " << r.fitness;
  ASSERT_EQ(r.degenerate_directions.size(), 1u);
  EXPECT_NEAR(std::abs(r.degenerate_directions[0](0)), 1, 1e-3) << r.degenerate_directions[0].transpose();
}

TEST(Icp, VoxelsKeepTheCentroidOfTheirPoints) {
  const std::vector<Point> pts = {Point(0.01, 0.01, 0.01), Point(0.03, 0.05, 0.07), Point(1.05, 0, 0)};
  const auto out = voxelDownsample(pts, 0.1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR((out[0] - Point(0.02, 0.03, 0.04)).norm(), 0, 1e-12);
  EXPECT_NEAR((out[1] - Point(1.05, 0, 0)).norm(), 0, 1e-12);
}

TEST(RegisterCli, TwoScansOfAMarsWorldThreeMetresApart) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::runCli("terrain --preset met --seed 1 --out " + dir.file("w"), &out), 0) << out;
  ASSERT_EQ(test::runCli("scan --world " + dir.file("w") + " --at 20,20 --out " + dir.file("a.pscan"), &out), 0) << out;
  ASSERT_EQ(test::runCli("scan --world " + dir.file("w") + " --at 23,21,10 --out " + dir.file("b.pscan"), &out), 0) << out;
  // Truth from the scans' own sensor poses: b's frame in a's.
  auto sensorPose = [&](const std::string& file) {
    EXPECT_EQ(test::runCli("info " + file, &out), 0) << out;
    const auto j = nlohmann::json::parse(out.substr(out.find('{')))["sensor_pose"];
    const auto q = j["quaternion_wxyz"], t = j["translation"];
    Pose p = Pose::Identity();
    p.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    p.translation() = Point(t[0], t[1], t[2]);
    return p;
  };
  const Pose truth = sensorPose(dir.file("a.pscan")).inverse() * sensorPose(dir.file("b.pscan"));
  // Started 0.4 m and 4 degrees off.
  ASSERT_EQ(test::runCli("register " + dir.file("b.pscan") + " " + dir.file("a.pscan") + " --init 3.3,0.7,0,0,0,14 --out " + dir.file("t.json"), &out), 0) << out;
  const auto j = nlohmann::json::parse(test::readText(dir.file("t.json")));
  Pose got = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) got.matrix()(r, c) = j["transform"][r][c].get<double>();
  EXPECT_LT((got.translation() - truth.translation()).norm(), 0.02) << out;
  EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * truth.linear()).angle(), 0.1 * kDegree) << out;
  for (const char* field : {"covariance", "fitness", "inlier_rmse_m", "iterations", "degenerate", "min_eigenvalue", "condition_number", "time_ms"})
    EXPECT_TRUE(j.contains(field)) << field;
  EXPECT_FALSE(j["degenerate"].get<bool>());
  EXPECT_GT(j["fitness"].get<double>(), 0.5);
  // Onto a's ITM as `itmnav mesh` writes it (faces, and each vertex's azimuth, elevation and
  // range): an ITM, matched point to triangle, as close to the truth.
  ASSERT_EQ(test::runCli("mesh " + dir.file("a.pscan") + " --out " + dir.file("a_itm.ply"), &out), 0) << out;
  ASSERT_EQ(test::runCli("register " + dir.file("b.pscan") + " " + dir.file("a_itm.ply") + " --init 3.3,0.7,0,0,0,14 --out " + dir.file("ti.json"), &out), 0)
      << out;
  const auto ji = nlohmann::json::parse(test::readText(dir.file("ti.json")));
  EXPECT_EQ(ji["target_kind"], "itm");
  EXPECT_EQ(ji["target_model"], "triangles (point to triangle)");
  Pose onto_itm = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) onto_itm.matrix()(r, c) = ji["transform"][r][c].get<double>();
  EXPECT_LT((onto_itm.translation() - truth.translation()).norm(), 0.02) << out;
  EXPECT_LT(Eigen::AngleAxisd(onto_itm.linear().transpose() * truth.linear()).angle(), 0.1 * kDegree) << out;
}

}  // namespace
}  // namespace itmnav::registration

namespace itmnav {
namespace {

TEST(ScanLocalization, AMissionRelocalizedByItsScansKnowsWhereItIsBetterThanOdometry) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::runCli("terrain --preset met --seed 2 --out " + dir.file("w"), &out), 0) << out;
  // scans+global: the scan-to-scan matching and, after it, the match against the global map.
  const int rc = test::runCli("mission --world " + dir.file("w") + " --from 5,8 --to 30,10 --out " + dir.file("m") + " --localization scans+global", &out);
  ASSERT_TRUE(rc == 0 || rc == 4) << out;
  std::vector<nlohmann::json> legs;
  {
    std::ifstream in(dir.file("m/legs.jsonl"));
    for (std::string line; std::getline(in, line);) legs.push_back(nlohmann::json::parse(line));
  }
  ASSERT_GE(legs.size(), 3u) << out;
  // Leg k's scan was taken where leg k - 1 ended: the error of the estimate before and after the
  // scan was registered.
  auto xyError = [](const nlohmann::json& a, const nlohmann::json& b) {
    return std::hypot(a[0].get<double>() - b[0].get<double>(), a[1].get<double>() - b[1].get<double>());
  };
  double before = 0, after = 0;
  int accepted = 0;
  for (const nlohmann::json& leg : legs) {  // every scan was matched against the global map too: accepted, or why not
    ASSERT_FALSE(leg["global_localization"].is_null()) << leg.dump();
    const std::string verdict = leg["global_localization"]["verdict"];
    EXPECT_TRUE(verdict == "accepted" || verdict.rfind("rejected: ", 0) == 0) << verdict;
    EXPECT_GT(leg["global_localization"]["iterations"].get<int>(), 0) << leg.dump();
  }
  for (std::size_t k = 1; k < legs.size(); ++k) {
    ASSERT_FALSE(legs[k]["localization"].is_null()) << "leg " << k;
    accepted += legs[k]["localization"]["accepted"].get<bool>();
    before += xyError(legs[k]["start_estimate"], legs[k - 1]["true_position"]);
    after += xyError(legs[k]["located_estimate"], legs[k - 1]["true_position"]);
  }
  EXPECT_GE(accepted, 1);
  EXPECT_LT(after, before) << "mean error before " << before / (legs.size() - 1) << " m, after " << after / (legs.size() - 1) << " m";
  // Arrived by its estimate, the rover scanned once more (MissionOptions::confirm_arrival): the
  // last leg is that scan, taken where the leg before it ended, with no drive, or with the rest
  // of the way driven on the corrected estimate (arrival_correction_m), which ends nearer the
  // true goal than the scan was taken.
  if (rc == 0) {
    const nlohmann::json& last = legs.back();
    const nlohmann::json& scanned_at = legs[legs.size() - 2]["true_position"];
    const double moved = xyError(last["true_position"], scanned_at);
    if (last["outcome_code"] == "arrival_confirmed") {
      EXPECT_LT(moved, 1e-6);
    } else {
      ASSERT_EQ(last["outcome_code"], "arrival_corrected") << last.dump();
      std::ifstream in(dir.file("m/mission.json"));
      const nlohmann::json mission = nlohmann::json::parse(in);
      EXPECT_GT(moved, 0.03);
      EXPECT_LT(moved, 0.55);  // from within goal_tolerance_m of the goal
      EXPECT_LT(mission["final_error_m"].get<double>(), xyError(scanned_at, mission["to"])) << mission.dump();
    }
  }
}

}  // namespace
}  // namespace itmnav

namespace itmnav {
namespace {

TEST(RegistrationExperiment, PairsEndCloserToTheTruthThanTheyStarted) {
  experiments::RegistrationExperimentOptions o;
  o.pairs = 4;
  o.seed = 3;
  const auto experiment = experiments::registrationExperiment(o);
  const nlohmann::json r = experiments::runSplitExperiment(*experiment);
  ASSERT_EQ(r["scanned"].get<int>(), 4) << r.dump(1);
  for (const auto& p : r["pairs_detail"]) {
    EXPECT_LT(p["translation_error_m"].get<double>(), p["initial_translation_error_m"].get<double>()) << p.dump();
    EXPECT_LT(p["rotation_error_deg"].get<double>(), p["initial_rotation_error_deg"].get<double>()) << p.dump();
    EXPECT_TRUE(std::isfinite(p["nees"].get<double>()));
  }
  EXPECT_GE(r["good"].get<int>(), 3) << experiment->format(r);
  EXPECT_NE(experiment->format(r).find("NEES mean"), std::string::npos);
}

TEST(RegistrationCovariance, ConsistentOnPairsOfASeedItWasNotSetOn) {
  // The covariance's constants were set on seeds 1 and 2 (200 pairs each; README). 40 pairs of
  // seed 4: the mean of 40 chi-square draws with 6 degrees of freedom is 6 +- 0.55, but a
  // registration's errors have a heavier tail than a Gaussian's, so the band is wider; the plain
  // inverse Hessian times 10 that this replaces averaged 15-22 on such pairs.
  experiments::RegistrationExperimentOptions o;
  o.pairs = 40;
  o.seed = 4;
  const auto experiment = experiments::registrationExperiment(o);
  const nlohmann::json r = experiments::runSplitExperiment(*experiment);
  EXPECT_GT(r["nees_mean"].get<double>(), 3.0) << experiment->format(r);
  EXPECT_LT(r["nees_mean"].get<double>(), 15.0) << experiment->format(r);
  EXPECT_GT(r["nees_median"].get<double>(), 2.5) << experiment->format(r);  // chi-square(6) median 5.35
  EXPECT_LT(r["nees_median"].get<double>(), 8.0) << experiment->format(r);
  // The accuracy goals, by true overlap.
  EXPECT_LT(r["translation_error_m_p95_overlap_50"].get<double>(), 0.02) << experiment->format(r);
  EXPECT_LT(r["rotation_error_deg_p95_overlap_50"].get<double>(), 0.1) << experiment->format(r);
  EXPECT_GE(r["good_rate_overlap_30"].get<double>(), 0.95) << experiment->format(r);
}

}  // namespace
}  // namespace itmnav
