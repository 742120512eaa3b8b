// How far a leg may drive on ground its scan resolved (navigation/resolved_drive.h).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "itmnav/core/geometry.h"
#include "itmnav/navigation/resolved_drive.h"
#include "planning_mesh.h"
#include "test_util.h"

namespace itmnav {
namespace {

constexpr double kSickStep = 0.33 * kDegree;

/// 12 m x 12 m of 0.2 m quads; a round bump `height` tall (1 m across) centred at (bump_x, 3).
terrain::Itm groundWithBump(double bump_x, double height, double cut_from_x = 1e9) {
  return test::heightFieldItm(
      60, 0.2,
      [=](double x, double y) {
        const double d2 = (x - bump_x) * (x - bump_x) + (y - 3) * (y - 3);
        return height * std::exp(-d2 / (2 * 0.15 * 0.15));
      },
      [=](double x, double) { return x > cut_from_x && x < cut_from_x + 1; });
}

/// The route along y = 3 from x = 0.6 to x = 11.4, a point every 10 cm.
std::vector<Point> routeAlongY3() {
  std::vector<Point> route;
  for (double x = 0.6; x <= 11.4 + 1e-9; x += 0.1) route.emplace_back(x, 3, 0);
  return route;
}

/// The limit along routeAlongY3 from a sensor at (0, 3, 0.8), within [2, 9] m; -1 when unknown.
double limitOn(const terrain::Itm& itm, double step, planning::CostKind cost = planning::CostKind::footprint) {
  planning::PlannerOptions options;
  options.cost = cost;
  planning::PlanningContext context(itm, options);
  return navigation::resolvedDriveLimit(routeAlongY3(), 0, Point(0, 3, 0.8), step, context, 2, 9).value_or(-1);
}

TEST(ResolvedDrive, FlatGroundIsDrivenToTheCap) {
  EXPECT_NEAR(limitOn(groundWithBump(7.5, 0), kSickStep), 9, 0.1);  // the route point nearest 9 m
}

TEST(ResolvedDrive, TheStopMovesBackToWhereTheBodyCanTurn) {
  // A hole 0.25 m beside the route where the 9 m cap would stop it: its rim is a hard edge
  // closer than the body's half-diagonal (0.40 m) + 5 cm.
  const terrain::Itm holed = test::heightFieldItm(
      60, 0.2, [](double, double) { return 0.0; },
      [](double x, double y) { return std::abs(x - 9.6) < 0.15 && y > 3.25 && y < 3.6; });
  const double limit = limitOn(holed, kSickStep);
  EXPECT_GT(limit, 8.2);
  EXPECT_LT(limit, 8.8);
}

TEST(ResolvedDrive, ABumpThatCouldHideARockStopsTheLegBeforeIt) {
  // 3 cm seen at 7.5 m: with the 4.6 cm a rock's top could hide there (0.33 degree rows) the
  // footprint could hold more than the 6 cm roughness limit.
  const double limit = limitOn(groundWithBump(7.5, 0.03), kSickStep);
  EXPECT_GT(limit, 5.5);
  EXPECT_LT(limit, 7.5 - 0.6 - 0.3);  // counted from x = 0.6; the bump's flank is in the footprint first
}

TEST(ResolvedDrive, AFinerSensorResolvesTheSameBump) {
  EXPECT_NEAR(limitOn(groundWithBump(7.5, 0.03), 0.1 * kDegree), 9, 0.1);
}

TEST(ResolvedDrive, TheSameBumpNearTheSensorIsResolved) {
  // 3 cm at 3 m: 1.7 cm could hide there.
  const terrain::Itm bump_at_3 = groundWithBump(3, 0.03);
  EXPECT_NEAR(limitOn(bump_at_3, kSickStep), 9, 0.1);
  // A taller one (Eq. 9 gives it 5.9 cm of roughness beside it) is not, however near: the leg
  // drives its minimum and scans again.
  EXPECT_DOUBLE_EQ(limitOn(groundWithBump(3, 0.08), kSickStep), 2);
}

TEST(ResolvedDrive, UnseenGroundOnTheRouteStopsTheLeg) {
  const double limit = limitOn(groundWithBump(7.5, 0, /*cut_from_x=*/8), kSickStep);
  EXPECT_GT(limit, 5);
  EXPECT_LT(limit, 8 - 0.6);
}

TEST(ResolvedDrive, WithoutRowsOrTheFootprintCostTheResolutionIsUnknown) {
  const terrain::Itm flat = groundWithBump(7.5, 0);
  EXPECT_DOUBLE_EQ(limitOn(flat, std::numeric_limits<double>::quiet_NaN()), -1);
  EXPECT_DOUBLE_EQ(limitOn(flat, kSickStep, planning::CostKind::slope), -1);
}

PolarScan scanWithRows(const std::vector<int>& rows, double step) {
  PolarScan scan;
  scan.rows = 100;
  scan.cols = 10;
  for (int r : rows)
    for (int c = 0; c < 10; ++c) {
      PolarSample s;
      s.row = r;
      s.col = c;
      s.elevation = 0.3 - r * step + (c % 2 ? 1e-5 : -1e-5);  // row 0 on top
      s.azimuth = c * 0.01;
      s.range = 5;
      scan.samples.push_back(s);
    }
  return scan;
}

TEST(ResolvedDrive, ElevationStepIsTheMedianGapBetweenAdjacentRows) {
  EXPECT_NEAR(navigation::scanElevationStep(scanWithRows({0, 1, 2, 3, 7, 8}, kSickStep)), kSickStep, 1e-12);
  // Rows with no return between two rows say nothing of the step: skipped, not averaged in.
  EXPECT_NEAR(navigation::scanElevationStep(scanWithRows({0, 4, 5, 9}, kSickStep)), kSickStep, 1e-12);
  EXPECT_TRUE(std::isnan(navigation::scanElevationStep(scanWithRows({0, 4}, kSickStep))));
  PolarScan unorganized = scanWithRows({0, 1, 2}, kSickStep);
  unorganized.rows = unorganized.cols = 0;
  EXPECT_TRUE(std::isnan(navigation::scanElevationStep(unorganized)));
}

TEST(ResolvedDrive, AMissionDrivesItsLegsAsFarAsItsScansResolvedThem) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::runCli("terrain --preset met --seed 2 --out " + dir.file("w"), &out), 0) << out;
  test::writeText(dir.file("c.yaml"), "mission: {max_resolved_drive_m: 9}\n");
  const int rc = test::runCli("--config " + dir.file("c.yaml") + " mission --world " + dir.file("w") + " --from 5,8 --to 40,12 --out " + dir.file("m"), &out);
  ASSERT_EQ(rc, 0) << out;
  std::ifstream in(dir.file("m/legs.jsonl"));
  int beyond_five = 0, legs = 0;
  for (std::string line; std::getline(in, line); ++legs) {
    const nlohmann::json leg = nlohmann::json::parse(line);
    const double limit = leg["drive_limit_m"];
    if (leg["outcome_code"] == "arrival_confirmed" || leg["outcome_code"] == "arrival_corrected") continue;
    EXPECT_GE(limit, 2) << leg.dump();
    EXPECT_LE(limit, 9) << leg.dump();
    beyond_five += limit > 5;
  }
  EXPECT_GE(legs, 3);
  EXPECT_GE(beyond_five, 1) << "no leg drove beyond the fixed 5 m";
  std::ifstream m(dir.file("m/mission.json"));
  const nlohmann::json mission = nlohmann::json::parse(m);
  EXPECT_EQ(mission["collisions"].get<int>(), 0);
}

}  // namespace
}  // namespace itmnav
