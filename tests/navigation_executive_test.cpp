// The executive against a fake rover: flat ground (and optionally a wall the global map does
// not know), exact kinematics and sensors, and faults on demand: a halt in the middle of a
// leg, empty scans. Checks the mission's outcome enums and that a fault stops it cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "itmnav/core/geometry.h"
#include "itmnav/core/errors.h"
#include "itmnav/atlas/atlas.h"
#include "itmnav/navigation/map_store.h"
#include "itmnav/navigation/mission.h"

namespace itmnav {
namespace {

class FakeRover : public RoverInterface {
 public:
  explicit FakeRover(double x, double y, double yaw) : x_(x), y_(y), yaw_(yaw) {}

  std::optional<double> wall_x;        ///< a wall 1.5 m tall across the world at this x
  int halt_after_drives = -1;          ///< halted once this many drive() calls were made
  std::set<int> empty_scans;           ///< scan() calls (0-based) that return no returns
  int drives = 0, drives_after_halt = 0, scans = 0;
  double max_x = -1e9;

  PolarScan scan() override {
    PolarScan s;
    s.sensor = "fake";
    if (empty_scans.count(scans++)) return s;
    const Pose sensor = truePose() * sensorMount();
    for (double az = 0; az < 360; az += 1.0)
      for (double el = -40; el <= -4; el += 0.75) {
        const Vector d_sensor = polarDirection(az * M_PI / 180, el * M_PI / 180);
        const Vector d = sensor.linear() * d_sensor;
        const Point o = sensor.translation();
        double t = d.z() < 0 ? -o.z() / d.z() : INFINITY;  // the ground, z = 0
        if (wall_x && d.x() != 0) {
          const double tw = (*wall_x - o.x()) / d.x();
          if (tw > 0 && tw < t && o.z() + tw * d.z() < 1.5) t = tw;
        }
        if (!(t < 15)) continue;
        PolarSample p;
        p.azimuth = az * M_PI / 180;
        p.elevation = el * M_PI / 180;
        p.range = t;
        s.samples.push_back(p);
      }
    return s;
  }
  Pose sensorMount() const override { return makePose(Point(0, 0, 1.0), 0); }
  void drive(double v, double omega, double dt) override {
    if (halted()) ++drives_after_halt;
    ++drives;
    const double d = v * dt, a = omega * dt;
    x_ += d * std::cos(yaw_ + 0.5 * a);
    y_ += d * std::sin(yaw_ + 0.5 * a);
    yaw_ += a;
    reading_.left_m += d - 0.5 * a * trackWidth();
    reading_.right_m += d + 0.5 * a * trackWidth();
    reading_.gyro = Vector(0, 0, omega);
    reading_.time_s += dt;
    reading_.at_rest = false;
    reading_.compass_yaw.reset();
    max_x = std::max(max_x, x_);
  }
  void rest(double dt) override {
    reading_.time_s += dt;
    reading_.gyro = Vector::Zero();
    reading_.accel = Vector(0, 0, 9.81);
    reading_.at_rest = true;
    reading_.compass_yaw = yaw_;
  }
  ProprioceptiveReading read() const override { return reading_; }
  std::optional<std::string> halted() const override {
    if (halt_after_drives >= 0 && drives >= halt_after_drives) return std::string("fake monitor: stop");
    return std::nullopt;
  }
  double trackWidth() const override { return 0.4; }
  Pose truePose() const { return makePose(Point(x_, y_, 0), yaw_); }

 private:
  double x_, y_, yaw_;
  ProprioceptiveReading reading_;
};

Dem flatMap() {
  Dem d;
  d.cols = 40;
  d.rows = 20;
  d.origin_x = 0;
  d.origin_y = 20;
  d.z.assign(static_cast<std::size_t>(d.cols) * d.rows, 0.0);
  return d;
}

navigation::MissionOptions options() {
  navigation::MissionOptions o;
  o.max_legs = 12;
  return o;
}

navigation::MissionResult run(FakeRover& rover, const Point& goal, const navigation::MissionOptions& o = options()) {
  rover.rest(1.0);
  return navigation::runMission(rover, flatMap(), rover.truePose(), goal, o);
}

TEST(Executive, FlatGroundArrivesAndSaysSo) {
  FakeRover rover(3, 10, 0);
  const auto m = run(rover, Point(18, 10, NAN));
  EXPECT_EQ(m.status, navigation::MissionOutcome::arrived) << m.outcome;
  EXPECT_TRUE(m.arrived);
  EXPECT_EQ(m.outcome, "arrived");
  EXPECT_LT(std::hypot(rover.truePose().translation().x() - 18, rover.truePose().translation().y() - 10), 0.6);
  ASSERT_GE(m.legs.size(), 2u);  // 15 m: beyond one scan's effective range
  for (std::size_t k = 0; k < m.legs.size(); ++k) EXPECT_EQ(m.legs[k].map_id, static_cast<int>(k));
  // The map is kept in its own frame; its world form is the pose applied.
  const auto& leg = m.legs.front();
  ASSERT_FALSE(leg.map.mesh.vertices.empty());
  EXPECT_NEAR(leg.map.pose.translation().z(), 1.0, 1e-9);
  EXPECT_NEAR((leg.map.worldMesh().vertices[0] - leg.map.pose * leg.map.mesh.vertices[0]).norm(), 0.0, 1e-12);
}

TEST(Executive, MaxLegTimeHoldsForTheWholeLegSnappedStartIncluded) {
  // The fake scan sees no ground within 1.19 m of the mast: every plan's start is snapped out of
  // that blind spot and driven to first. max_leg_time_s bounds the leg, not each of its parts.
  FakeRover rover(3, 10, 0);
  navigation::MissionOptions o = options();
  o.max_leg_time_s = 8.0;  // longer than the drive to the snapped start (~5 s here), shorter than the whole leg
  o.max_legs = 4;
  const int max_steps = static_cast<int>(std::lround(o.max_leg_time_s / o.control_dt_s));
  std::vector<int> steps;
  int before = 0;
  rover.rest(1.0);
  const auto m = navigation::runMission(rover, flatMap(), rover.truePose(), Point(18, 10, NAN), o, [&](const navigation::Leg&) {
    steps.push_back(rover.drives - before);
    before = rover.drives;
  });
  ASSERT_FALSE(steps.empty()) << m.outcome;
  int snapped = 0;
  for (std::size_t k = 0; k < m.legs.size(); ++k) {
    const auto& leg = m.legs[k];
    if (leg.choice.found) snapped += (leg.start_estimate - leg.choice.plan.start).head<2>().norm() > 0.05;
    EXPECT_LE(steps[k], max_steps) << "leg " << k << ": " << leg.outcome;
  }
  EXPECT_GE(snapped, 1) << "no leg had a snapped start: the test proves nothing";
}

TEST(Executive, HaltInTheMiddleOfALegStopsTheMission) {
  FakeRover rover(3, 10, 0);
  rover.halt_after_drives = 30;
  const auto m = run(rover, Point(18, 10, NAN));
  EXPECT_EQ(m.status, navigation::MissionOutcome::safety_stop) << m.outcome;
  EXPECT_FALSE(m.arrived);
  EXPECT_EQ(m.outcome, "safety stop: fake monitor: stop");
  ASSERT_EQ(m.legs.size(), 1u);
  EXPECT_EQ(m.legs[0].status, navigation::LegOutcome::safety_stop);
  EXPECT_EQ(rover.drives_after_halt, 0);
}

TEST(Executive, EmptyFirstScanStopsWithAReason) {
  FakeRover rover(3, 10, 0);
  rover.empty_scans = {0};
  const auto m = run(rover, Point(18, 10, NAN));
  EXPECT_EQ(m.status, navigation::MissionOutcome::no_waypoint) << m.outcome;
  EXPECT_FALSE(m.arrived);
  EXPECT_NE(m.outcome.find("stopped"), std::string::npos) << m.outcome;
  EXPECT_EQ(rover.drives, 0);
}

TEST(Executive, EmptyScanFallsBackOnTheEarlierMapCoveringTheRover) {
  FakeRover rover(3, 10, 0);
  rover.empty_scans = {1};
  const auto m = run(rover, Point(18, 10, NAN));
  ASSERT_GE(m.legs.size(), 2u) << m.outcome;
  EXPECT_EQ(m.legs[1].scan_returns, 0u);
  EXPECT_TRUE(m.legs[1].choice.found) << m.legs[1].choice.message;
  EXPECT_NE(m.legs[1].choice.message.find("earlier scan"), std::string::npos) << m.legs[1].choice.message;
  EXPECT_EQ(m.status, navigation::MissionOutcome::arrived) << m.outcome;
}

TEST(Executive, AWallTheGlobalMapDoesNotKnowIsNeverDrivenInto) {
  FakeRover rover(3, 10, 0);
  rover.wall_x = 9.0;  // across the whole world: the goal cannot be reached
  navigation::MissionOptions o = options();
  o.max_legs = 6;
  const auto m = run(rover, Point(18, 10, NAN), o);
  EXPECT_FALSE(m.arrived) << m.outcome;
  EXPECT_NE(m.status, navigation::MissionOutcome::arrived);
  // The body reaches 0.42 m from its centre; the plan keeps the footprint radius clear.
  EXPECT_LT(rover.max_x, 9.0 - 0.42) << m.outcome;
}

TEST(MapStore, MapsCoveringAPointNewestFirstAndRePlacedByTheirRelations) {
  TriangleMesh square;
  square.vertices = {Point(0, 0, 0), Point(4, 0, 0), Point(4, 4, 0), Point(0, 4, 0)};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  atlas::Atlas db = atlas::Atlas::inMemory();
  navigation::AtlasMapStore store(db, {"test", true, 0});
  PolarScan scan;
  scan.sensor = "sick360";
  scan.samples = {{0.1, -0.3, 2.0, 0, -1, -1}};
  const auto placed = [](double x, double variance) { return withDiagonalCovariance(makePose(Point(x, 0, 0), 0), Tangent6::Constant(variance)); };
  const int a = store.add(square, placed(0, 1e-4), &scan);
  const int b = store.add(square, placed(2, 1.0), &scan);  // odometry: far less sure of b
  EXPECT_EQ(store.mapsCovering(3, 2), (std::vector<int>{b, a}));
  EXPECT_EQ(store.mapsCovering(5, 2), (std::vector<int>{b}));
  EXPECT_TRUE(store.mapsCovering(7, 2).empty());
  EXPECT_EQ(store.mapsCovering(7, 2, 2.5), (std::vector<int>{b}));  // a centroid within 2.5 m
  EXPECT_NEAR(store.map(b).pose.translation().x(), 2.0, 1e-12);
  // The Atlas holds the site, per leg an ITM and its scan, and the relations that place them;
  // the odometry relation a -> b takes the two estimates as independent.
  EXPECT_EQ(db.maps("site").size(), 1u);
  EXPECT_EQ(db.maps("itm").size(), 2u);
  EXPECT_EQ(db.maps("scan").size(), 2u);
  const auto odometry = db.relations(store.atlasId(a), store.atlasId(b));
  ASSERT_EQ(odometry.size(), 1u);
  EXPECT_NEAR(odometry[0].relative.covariance(0, 0), 1.0 + 1e-4, 1e-9);
  const auto derived = db.pose(store.atlasId(b));
  ASSERT_TRUE(derived);
  EXPECT_NEAR(derived->chain.relation.covariance(0, 0), 1.0 + 2e-4, 1e-9);
  EXPECT_EQ(db.mapsCovering(5, 2), (std::vector<long long>{store.atlasId(b), *store.atlasScanId(b)}));
  // A scan match puts b 10 m from a: b and its world ITM move, its geometry does not.
  store.relate(a, b, placed(10, 1e-6), "icp");
  EXPECT_NEAR(store.map(b).pose.translation().x(), 10.0, 1e-3);
  EXPECT_EQ(store.mapsCovering(13, 2), (std::vector<int>{b}));
  EXPECT_NEAR(store.worldItm(b).mesh.vertices[1].x(), 14.0, 1e-3);
  EXPECT_NEAR(store.map(b).mesh.vertices[1].x(), 4.0, 1e-12);  // geometry untouched
  EXPECT_NEAR(store.map(a).pose.translation().x(), 0.0, 1e-12);  // a's chain does not pass through b
  EXPECT_THROW(store.map(7), InvalidArgument);
}

}  // namespace
}  // namespace itmnav
