// Navigation: segmentation on hand-built cases, the controller's convergence, noise-free
// odometry against the truth, and a short mission on a small emulated terrain.
#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/geometry.h"
#include "itmnav/experiments/sim_mission.h"
#include "itmnav/navigation/path_follower.h"
#include "itmnav/navigation/segmentation.h"
#include "itmnav/sim/random.h"
#include "planning_mesh.h"

namespace itmnav {
namespace {

/// A 30 m x 30 m flat ITM (0.25 m grid) with the given holes (unseen terrain).
terrain::Itm flatWith(const std::function<bool(double, double)>& cut) { return test::heightFieldItm(120, 0.25, [](double, double) { return 0.0; }, cut); }

bool inDisc(double x, double y, double cx, double cy, double r) { return std::hypot(x - cx, y - cy) < r; }

TEST(Segmentation, OpenTerrainCutsTheGlobalPathAtTenMetres) {
  const terrain::Itm itm = flatWith([](double x, double y) { return inDisc(x, y, 12, 15, 0.6); });  // the mast's blind spot
  planning::PlanningContext ctx(itm, {});
  const std::vector<Point> path = {Point(12, 15, 0), Point(28, 15, 0)};
  std::size_t progress = 0;
  const auto w = navigation::chooseWaypoint(ctx, path, Point(12, 15, 0), Point(28, 15, 0), {}, &progress);
  ASSERT_TRUE(w.found) << w.message;
  EXPECT_EQ(w.range_m, 10);
  EXPECT_GT(w.coverage, 0.95);
  EXPECT_FALSE(w.to_goal);
  EXPECT_NEAR(w.cut.x(), 22, 1e-9);
  EXPECT_LT(std::hypot(w.waypoint.x() - 22, w.waypoint.y() - 15), 1.0 + 0.25);  // a cell with a corner within 1 m
  EXPECT_EQ(w.step_backs, 0);
  EXPECT_EQ(w.plan.status, planning::PlanStatus::ok);
}

TEST(Segmentation, ClutteredScanShortensTheRangeToFourMetres) {
  // Shadows everywhere: holes on a 1.5 m lattice leave most of the annulus unseen.
  const terrain::Itm itm = flatWith([](double x, double y) {
    const double fx = std::fmod(x, 1.5), fy = std::fmod(y, 1.5);
    return inDisc(x, y, 5, 15, 0.6) || (std::hypot(fx - 0.75, fy - 0.75) < 0.6 && !inDisc(x, y, 5, 15, 1.5) && std::abs(y - 15) > 0.8);
  });
  planning::PlanningContext ctx(itm, {});
  const std::vector<Point> path = {Point(5, 15, 0), Point(28, 15, 0)};
  const auto w = navigation::chooseWaypoint(ctx, path, Point(5, 15, 0), Point(28, 15, 0), {});
  EXPECT_LT(w.coverage, 0.6);
  EXPECT_EQ(w.range_m, 4);
  ASSERT_TRUE(w.found) << w.message;
  EXPECT_NEAR(w.cut.x(), 9, 1e-9);
  EXPECT_LT(std::hypot(w.waypoint.x() - 9, w.waypoint.y() - 15), 1.0 + 0.25);
}

TEST(Segmentation, IsolatedCellBehindAShadowStepsBackAlongThePath) {
  // The cut at 10 m falls on an island ringed by unseen terrain: unreachable, so the
  // way-point moves back along the global path to the last reachable point before the ring.
  const terrain::Itm itm = flatWith([](double x, double y) {
    const double d = std::hypot(x - 15, y - 15);
    return inDisc(x, y, 5, 15, 0.6) || (d > 1.6 && d < 3.0);
  });
  planning::PlanningContext ctx(itm, {});
  const std::vector<Point> path = {Point(5, 15, 0), Point(28, 15, 0)};
  const auto w = navigation::chooseWaypoint(ctx, path, Point(5, 15, 0), Point(28, 15, 0), {});
  ASSERT_TRUE(w.found) << w.message;
  EXPECT_GT(w.step_backs, 0);
  EXPECT_LT(w.waypoint.x(), 12.0 + 0.5);  // before the ring (it starts at x = 12)
  EXPECT_GT(w.waypoint.x(), 9.0);         // but as far along as it could
  EXPECT_EQ(w.plan.status, planning::PlanStatus::ok);
}

TEST(Segmentation, DetourGoesToTheBestCellTheRoverCanReach) {
  // Unseen terrain cuts the scan from top to bottom 2 m east of the rover, and runs along the
  // global path from the blind spot to the cut: no point of the path is reachable. The global
  // map prefers the cells beyond the cut, which the rover cannot reach (nor snap to: they lie
  // beyond the snap radius); the detour must take the best cell on its own side instead.
  const terrain::Itm itm = flatWith([](double x, double y) {
    return inDisc(x, y, 5, 15, 0.6) || (x > 6.9 && x < 7.5) || (x > 5.6 && x < 7.5 && std::abs(y - 15) < 1);
  });
  planning::PlanningContext ctx(itm, {});
  const std::vector<Point> path = {Point(5, 15, 0), Point(28, 15, 0)};
  navigation::GlobalKnowledge global;
  global.cost_to_goal = [](double x, double y) { return std::hypot(x - 28, y - 25); };
  const double here = global.cost_to_goal(5, 15);
  navigation::SegmentationOptions o;
  o.search_radius_m = 0.3;  // no cell beside the path stands in for it
  std::size_t progress = 0;
  const auto w = navigation::chooseWaypoint(ctx, path, Point(5, 15, 0), Point(28, 15, 0), o, &progress, global);
  ASSERT_TRUE(w.found) << w.message;
  EXPECT_NE(w.message.find("detour"), std::string::npos) << w.message;
  EXPECT_LT(w.waypoint.x(), 6.9);
  EXPECT_LT(global.cost_to_goal(w.waypoint.x(), w.waypoint.y()), here - 1.0);
  EXPECT_EQ(w.plan.status, planning::PlanStatus::ok);
}

TEST(Segmentation, DetourReachIsJudgedInTheDirectionTheRoverDrives) {
  // A 14-degree slope falling towards +x; the rover may descend 25 degrees but climb only 10.
  // Unseen terrain covers the global path beyond the blind spot, so only the detour is left,
  // and the cells the global map prefers lie downhill: reachable driving down, not up. A reach
  // computed the other way round (cell -> rover, uphill) would find none.
  const double g = std::tan(14 * M_PI / 180);
  const terrain::Itm itm = test::heightFieldItm(
      120, 0.25, [g](double x, double) { return -g * x; },
      [](double x, double y) { return inDisc(x, y, 5, 15, 0.6) || (x > 5.6 && std::abs(y - 15) < 1.2); });
  planning::PlannerOptions po;
  po.rover.theta_max_deg = 10;
  po.rover.theta_min_deg = -25;
  planning::PlanningContext ctx(itm, po);
  const std::vector<Point> path = {Point(5, 15, -g * 5), Point(28, 15, -g * 28)};
  navigation::GlobalKnowledge global;
  global.cost_to_goal = [](double x, double y) { return std::hypot(x - 28, y - 15); };
  navigation::SegmentationOptions o;
  o.search_radius_m = 0.3;
  std::size_t progress = 0;
  const auto w = navigation::chooseWaypoint(ctx, path, Point(5, 15, -g * 5), Point(28, 15, -g * 28), o, &progress, global);
  ASSERT_TRUE(w.found) << w.message;
  EXPECT_NE(w.message.find("detour"), std::string::npos) << w.message;
  EXPECT_GT(w.waypoint.x(), 6.5);  // downhill, towards the goal
  // The two reaches differ on this slope: from the rover's cell downhill is open, uphill not.
  const int rover_cell = ctx.locator.locate(4.0, 15);
  const int below = ctx.locator.locate(9.0, 17.5);
  ASSERT_GE(rover_cell, 0);
  ASSERT_GE(below, 0);
  EXPECT_TRUE(std::isfinite(planning::costFromStart(itm, *ctx.cost, rover_cell)[below]));
  EXPECT_FALSE(std::isfinite(planning::costToGoal(itm, *ctx.cost, rover_cell)[below]));
}

TEST(Segmentation, GoalInsideTheRangeIsPlannedDirectly) {
  const terrain::Itm itm = flatWith([](double x, double y) { return inDisc(x, y, 5, 15, 0.6); });
  planning::PlanningContext ctx(itm, {});
  const auto w = navigation::chooseWaypoint(ctx, {Point(5, 15, 0), Point(12, 18, 0)}, Point(5, 15, 0), Point(12, 18, 0), {});
  ASSERT_TRUE(w.found);
  EXPECT_TRUE(w.to_goal);
  EXPECT_NEAR(w.waypoint.x(), 12, 1e-9);
  EXPECT_NEAR(w.waypoint.y(), 18, 1e-9);
}

TEST(Controller, AstolfiConvergesToTheGoalPoseFromAnyStart) {
  const std::uint64_t seed = 31;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  sim::Rng rng(seed);
  navigation::ControllerOptions o;
  for (int run = 0; run < 40; ++run) {
    Eigen::Vector3d pose(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-M_PI, M_PI));
    const Eigen::Vector3d goal(0, 0, rng.uniform(-M_PI, M_PI));
    for (int k = 0; k < 6000; ++k) {  // unicycle, 10 ms steps, 60 s
      const auto c = navigation::astolfi(pose, goal, o);
      const double dt = 0.01;
      pose.x() += c.v * std::cos(pose.z()) * dt;
      pose.y() += c.v * std::sin(pose.z()) * dt;
      pose.z() = wrapPi(pose.z() + c.omega * dt);
    }
    EXPECT_LT(std::hypot(pose.x(), pose.y()), 0.02) << run;
    EXPECT_LT(std::abs(wrapPi(pose.z() - goal.z())), 0.05) << run;
  }
}

TEST(Controller, FollowerReachesTheEndOfAPathAndNeverReverses) {
  const std::vector<Point> path = planning::catmullRom({Point(0, 0, 0), Point(4, 0, 0), Point(6, 3, 0), Point(2, 6, 0)}, 0.5);
  navigation::PathFollower f(path);
  Eigen::Vector3d pose(0, -0.3, 0.5);
  double worst = 0;
  bool done = false;
  for (int k = 0; k < 4000 && !done; ++k) {
    const auto c = f.update(makePose(Point(pose.x(), pose.y(), 0), pose.z()));
    done = c.done;
    EXPECT_GE(c.v, 0.0);
    pose.x() += c.v * std::cos(pose.z()) * 0.05;
    pose.y() += c.v * std::sin(pose.z()) * 0.05;
    pose.z() = wrapPi(pose.z() + c.omega * 0.05);
    double d = 1e9;
    for (const Point& p : path) d = std::min(d, std::hypot(p.x() - pose.x(), p.y() - pose.y()));
    if (k > 40) worst = std::max(worst, d);
  }
  EXPECT_TRUE(done);
  EXPECT_LT(std::hypot(pose.x() - 2, pose.y() - 6), 0.2);
  EXPECT_LT(worst, 0.35);  // stays near the path
}

/// A small world keeps the tests quick.
sim::TerrainOptions smallTerrain() {
  sim::TerrainOptions t;
  t.width_m = 24;
  t.depth_m = 14;
  t.cell_m = 0.1;
  t.hill_radius_m = 3;
  t.hill_height_m = 0.8;
  t.rock_density_scale = 0.3;
  return t;
}

TEST(Odometry, NoiseFreeRunMatchesTheTruth) {
  const sim::World world = sim::makeMetWorld(5, smallTerrain());
  const spatial::RayCaster caster(world.mesh);
  sim::RoverSimOptions ro;
  ro.noise_free = true;
  ro.ground_clearance_m = 1e9;  // this test is about odometry, not rocks
  sim::SimulatedRover rover(world, caster, sim::sensorPreset("sick360"), 3, 3, 0.0, ro);
  estimation::Odometry odo(rover.truePose(), rover.read());
  for (int k = 0; k < 400 && !rover.halted(); ++k) {
    rover.drive(0.3, 0.12 * std::sin(k * 0.03), 0.1);
    odo.update(rover.read());
  }
  ASSERT_FALSE(rover.halted().has_value()) << *rover.halted();
  const double travelled = rover.distanceTravelled();
  ASSERT_GT(travelled, 10);
  const double err = (odo.pose().translation() - rover.truePose().translation()).norm();
  EXPECT_LT(err, 0.005 * travelled + 0.02) << "travelled " << travelled;
  EXPECT_LT(Eigen::AngleAxisd(odo.pose().linear().transpose() * rover.truePose().linear()).angle(), 0.01);
  // With the default noise and slip the error is larger but bounded (paper: 2.19 % +- 2.25 %).
  sim::RoverSimOptions rn;
  rn.ground_clearance_m = 1e9;
  sim::SimulatedRover noisy(world, caster, sim::sensorPreset("sick360"), 3, 3, 0.0, rn);
  estimation::Odometry odo2(noisy.truePose(), noisy.read());
  for (int k = 0; k < 400 && !noisy.halted(); ++k) {
    noisy.drive(0.3, 0.12 * std::sin(k * 0.03), 0.1);
    odo2.update(noisy.read());
  }
  const double err2 = (odo2.pose().translation() - noisy.truePose().translation()).norm();
  EXPECT_GT(err2, err);
  EXPECT_LT(err2, 0.08 * noisy.distanceTravelled());
}

TEST(Mission, ShortMissionOnASmallTerrainReachesItsGoal) {
  const sim::World world = sim::makeMetWorld(5, smallTerrain());
  const spatial::RayCaster caster(world.mesh);
  experiments::SimMissionOptions o;
  o.lidar.azimuth_step_deg = 1.0;  // a coarser scan keeps the test quick
  o.lidar.elevation_step_deg = 0.66;
  o.mission.max_legs = 20;
  std::vector<int> legs;
  const auto r = experiments::runSimulatedMission(world, caster, Point(3, 5, NAN), Point(20, 9, NAN), o,
                                                  [&](const navigation::Leg& leg, const Pose&) { legs.push_back(leg.index); });
  EXPECT_TRUE(r.summary["reached"].get<bool>()) << r.summary.dump(2);
  EXPECT_EQ(r.summary["collisions"], 0);
  EXPECT_EQ(r.summary["tipovers"], 0);
  EXPECT_GE(r.summary["n_scans"].get<int>(), 3);  // beyond one scan's reach: several legs
  EXPECT_EQ(legs.size(), r.mission.legs.size());
  EXPECT_LT(r.summary["final_error_m"].get<double>(), 1.5);
  const auto j = experiments::missionJson(r);
  for (const char* key : {"reached", "final_error_m", "distance_travelled_m", "n_scans", "collisions", "tipovers", "odometry_error_pct",
                          "wall_time_s", "legs", "global_path", "travelled_true", "odometry_track"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["legs"][0].contains("waypoint"));
  EXPECT_TRUE(j["legs"][0].contains("local_path"));
  EXPECT_TRUE(j["legs"][0].contains("plan_time_ms"));
}

}  // namespace
}  // namespace itmnav
