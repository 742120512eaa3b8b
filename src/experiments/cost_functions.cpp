#include "itmnav/experiments/cost_functions.h"

#include <cmath>
#include <sstream>

#include "itmnav/report/json.h"
#include "itmnav/terrain/dem_mesh.h"
#include "itmnav/terrain/itm.h"

namespace itmnav::experiments {
namespace {

/// Length over the terrain and slopes (length-weighted mean, max) of the cells under a
/// polyline sampled every `step` metres.
nlohmann::json profile(const terrain::Itm& itm, const planning::CellLocator& loc, const std::vector<Point>& line, double step = 0.25) {
  double length = 0, slope_sum = 0, weight = 0, worst = 0;
  Point prev(NAN, NAN, NAN);
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Point &a = line[k - 1], &b = line[k];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() / step)));
    for (int s = 0; s <= n; ++s) {
      const Point p = a + (b - a) * (double(s) / n);
      const int c = loc.locate(p.x(), p.y());
      if (c < 0) continue;
      const Point q = planning::pointOnCell(itm, c, p.x(), p.y());
      if (std::isfinite(prev.x())) {
        const double d = (q - prev).norm();
        length += d;
        slope_sum += d * itm.slope[c];
        weight += d;
      }
      worst = std::max(worst, itm.slope[c]);
      prev = q;
    }
  }
  return {{"length_m", length}, {"mean_slope_deg", weight > 0 ? slope_sum / weight * 180 / M_PI : 0}, {"max_slope_deg", worst * 180 / M_PI}};
}

}  // namespace

nlohmann::json runCostFunctions(const CostFunctionsOptions& o) {
  const sim::World world = sim::makeMetWorld(o.seed, o.terrain);
  nlohmann::json r = runCostFunctions(world.global_dem, o);
  r["seed"] = o.seed;
  return r;
}

nlohmann::json runCostFunctions(const Dem& dem, const CostFunctionsOptions& o) {
  const terrain::Itm itm = terrain::buildItm(terrain::demToMesh(dem));
  const planning::CellLocator loc(itm);
  nlohmann::json out = {{"from", {o.from.x(), o.from.y()}}, {"to", {o.to.x(), o.to.y()}}, {"cells", itm.cellCount()},
                        {"slope_max_deg", o.rover.slope_max_deg}, {"paths", nlohmann::json::array()}};
  nlohmann::json direct = profile(itm, loc, {o.from, o.to});
  direct["name"] = "direct line";
  direct["status"] = "ok";
  out["paths"].push_back(direct);
  struct Variant {
    const char* name;
    planning::CostKind cost;
    double slope_weight;
  };
  for (const Variant& v : {Variant{"shortest acceptable", planning::CostKind::slope, 0.0}, Variant{"low slope cost", planning::CostKind::slope, 1.0},
                           Variant{"high slope cost", planning::CostKind::slope, o.high_slope_weight},
                           Variant{"rover footprint", planning::CostKind::footprint, 0.0}}) {
    planning::PlannerOptions po;
    po.cost = v.cost;
    po.rover = o.rover;
    po.rover.slope_weight = v.slope_weight;
    const planning::PlanResult p = planning::plan(itm, o.from, o.to, po);
    nlohmann::json row = p.status == planning::PlanStatus::ok ? profile(itm, loc, p.waypoints) : nlohmann::json::object();
    row["name"] = v.name;
    row["status"] = planning::statusName(p.status);
    row["time_ms"] = p.stats.time_ms;
    row["weighted_slope_deg"] = p.stats.weighted_slope_deg;
    row["waypoints"] = p.waypoints.size();
    row["path"] = report::pointsToJson(p.waypoints);
    out["paths"].push_back(row);
  }
  return out;
}

std::string formatCostFunctions(const nlohmann::json& r) {
  std::ostringstream s;
  char line[256];
  s << "Fig. 10 re-run on the global map (" << r["cells"] << " cells), from (" << r["from"][0] << ", " << r["from"][1] << ") to ("
    << r["to"][0] << ", " << r["to"][1] << "); acceptable cells up to " << r["slope_max_deg"] << " deg\n";
  std::snprintf(line, sizeof line, "%-22s %8s %10s %11s %10s %9s\n", "path", "status", "length m", "mean slope", "max slope", "time ms");
  s << line;
  for (const auto& p : r["paths"]) {
    if (p["status"] != "ok") {
      std::snprintf(line, sizeof line, "%-22s %8s\n", p["name"].get<std::string>().c_str(), p["status"].get<std::string>().c_str());
    } else {
      std::snprintf(line, sizeof line, "%-22s %8s %10.2f %10.2f° %9.2f° %9.1f\n", p["name"].get<std::string>().c_str(), "ok",
                    p["length_m"].get<double>(), p["mean_slope_deg"].get<double>(), p["max_slope_deg"].get<double>(),
                    p.value("time_ms", 0.0));
    }
    s << line;
  }
  return s.str();
}

}  // namespace itmnav::experiments
