// The factors of Eq. 1 that the console shows (CostModel::edgeTerms) are the planner's own: the
// same cost bit for bit, the product of the factors, and a plan's edge costs add up to its cost.
#include <gtest/gtest.h>

#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/planning/planner.h"
#include "itmnav/report/json.h"
#include "itmnav/sim/random.h"
#include "planning_mesh.h"

namespace itmnav {
namespace {

TEST(PlanningTerms, EdgeTermsGiveEdgeCostBitForBitForEveryModelAndEdge) {
  const terrain::Itm itm = test::randomTerrain(20261219);
  for (auto kind : {planning::CostKind::distance, planning::CostKind::slope, planning::CostKind::footprint}) {
    planning::PlannerOptions o;
    o.cost = kind;
    planning::PlanningContext ctx(itm, o);  // with the clearance wrapper the planner uses
    auto bare = planning::makeCostModel(kind, itm, o.rover);
    int finite = 0, refused_by_clearance = 0;
    for (int j = 0; j < static_cast<int>(itm.cellCount()); ++j)
      for (int i : itm.neighbours[static_cast<std::size_t>(j)]) {
        if (i < 0) continue;
        const planning::EdgeTerms t = ctx.cost->edgeTerms(i, j);
        const double c = ctx.cost->edgeCost(i, j);
        ASSERT_TRUE(t.cost == c || (std::isinf(t.cost) && std::isinf(c))) << planning::costKindName(kind) << " " << i << "->" << j;
        const planning::EdgeTerms b = bare->edgeTerms(i, j);
        ASSERT_TRUE(b.cost == bare->edgeCost(i, j) || (std::isinf(b.cost) && std::isinf(bare->edgeCost(i, j))));
        EXPECT_EQ(t.footprint, kind == planning::CostKind::footprint);
        if (!t.cleared) {
          ++refused_by_clearance;
          EXPECT_TRUE(std::isinf(t.cost));
          continue;
        }
        if (!std::isfinite(t.cost)) continue;
        ++finite;
        EXPECT_DOUBLE_EQ(t.cost, t.distance_m * t.alpha * t.beta * t.gamma * t.area_term);
      }
    EXPECT_GT(finite, 500) << planning::costKindName(kind);
    EXPECT_GT(refused_by_clearance, 0) << "the random terrain's holes need clearance";
  }
}

TEST(PlanningTerms, PlanEdgeCostsSumToThePlanCost) {
  // Gentle waves with a round hole in the middle: the plans bend around it.
  const terrain::Itm itm = test::heightFieldItm(
      60, 0.1, [](double x, double y) { return 0.05 * std::sin(2 * x) * std::cos(3 * y); },
      [](double x, double y) { return std::hypot(x - 3, y - 3) < 0.8; });
  int plans = 0;
  for (const auto& [a, b] : std::vector<std::pair<Point, Point>>{{{0.5, 0.5, NAN}, {5.5, 5.5, NAN}},
                                                                  {{0.5, 5.5, NAN}, {5.5, 0.5, NAN}},
                                                                  {{0.5, 3.0, NAN}, {5.5, 3.0, NAN}}}) {
    const auto r = planning::plan(itm, a, b);
    ASSERT_EQ(r.status, planning::PlanStatus::ok) << r.message;
    ++plans;
    ASSERT_EQ(r.edge_costs.size(), r.cells.size());
    EXPECT_EQ(r.edge_costs.front(), 0.0);
    double sum = 0;
    for (double c : r.edge_costs) sum += c;
    EXPECT_NEAR(sum, r.stats.cost, 1e-9 * r.stats.cost);  // the start is on a good cell: no initial cost
  }
  EXPECT_EQ(plans, 3);
}

TEST(PlanningTerms, CostOptionsRoundTripAndNameTheBadField) {
  planning::PlannerOptions o;
  o.cost = planning::CostKind::slope;
  o.area_term = planning::AreaTerm::paper;
  o.rover.footprint_radius_m = 0.61;
  o.rover.exact_footprint = true;
  const nlohmann::json j = report::costOptionsToJson(o);
  const planning::PlannerOptions back = report::costOptionsFromJson(j, "planner.json");
  EXPECT_EQ(back.cost, o.cost);
  EXPECT_EQ(back.area_term, o.area_term);
  EXPECT_EQ(back.rover.footprint_radius_m, 0.61);
  EXPECT_TRUE(back.rover.exact_footprint);
  EXPECT_EQ(report::costOptionsToJson(back), j);

  nlohmann::json bad = j;
  bad["rover"]["ka"] = "two";
  try {
    report::costOptionsFromJson(bad, "planner.json");
    FAIL() << "a string for rover.ka was accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rover.ka"), std::string::npos) << e.what();
  }
  bad = j;
  bad.erase("cost");
  EXPECT_THROW(report::costOptionsFromJson(bad, "planner.json"), ParseError);
  bad = j;
  bad["area_term"] = "huge";
  EXPECT_THROW(report::costOptionsFromJson(bad, "planner.json"), ParseError);
}

}  // namespace
}  // namespace itmnav
