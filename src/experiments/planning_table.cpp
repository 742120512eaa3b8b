#include "itmnav/experiments/planning_table.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/io/scan_io.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/random.h"
#include "itmnav/spatial/ray_caster.h"
#include "itmnav/terrain/itm.h"
#include "lazy_world.h"
#include "summary.h"

namespace itmnav::experiments {
namespace {

struct ScanJob {
  std::string name;
  terrain::Itm itm;
  Point origin;         ///< scan origin in the ITM's frame
  bool inside_terrain;  ///< destinations must fall inside [0, W] x [0, D] (simulated scans)
  std::uint64_t seed;
  double snap_radius_m = 2.0;  ///< real sensors on tall mounts see no ground for metres around them
};

/// One A* query's numbers, as a unit records them (JSON) and the table summarises them.
struct Query {
  bool real = false;  ///< a real capture (else a simulated scan)
  double distance = 0;
  bool ok = false;
  double time_ms = 0, setup_ms = 0, blind_m = 0, length_m = 0, euclidean_m = 0, euclidean_snapped_m = 0, points = 0;
  double max_slope_deg = 0, weighted_slope_deg = 0, nodes = 0;
  double dijkstra_time_ms = 0, dijkstra_setup_ms = 0, dijkstra_nodes = 0;
};

nlohmann::json toJson(const Query& q) {
  return {{"real", q.real}, {"distance_m", q.distance}, {"ok", q.ok}, {"time_ms", q.time_ms}, {"setup_ms", q.setup_ms},
          {"blind_m", q.blind_m}, {"length_m", q.length_m}, {"euclidean_m", q.euclidean_m},
          {"euclidean_snapped_m", q.euclidean_snapped_m}, {"points", q.points}, {"max_slope_deg", q.max_slope_deg},
          {"weighted_slope_deg", q.weighted_slope_deg}, {"nodes", q.nodes}, {"dijkstra_time_ms", q.dijkstra_time_ms},
          {"dijkstra_setup_ms", q.dijkstra_setup_ms}, {"dijkstra_nodes", q.dijkstra_nodes}};
}

Query queryFromJson(const nlohmann::json& j) {
  Query q;
  q.real = j.at("real").get<bool>();
  q.distance = j.at("distance_m").get<double>();
  q.ok = j.at("ok").get<bool>();
  q.time_ms = j.at("time_ms").get<double>();
  q.setup_ms = j.at("setup_ms").get<double>();
  q.blind_m = j.at("blind_m").get<double>();
  q.length_m = j.at("length_m").get<double>();
  q.euclidean_m = j.at("euclidean_m").get<double>();
  q.euclidean_snapped_m = j.at("euclidean_snapped_m").get<double>();
  q.points = j.at("points").get<double>();
  q.max_slope_deg = j.at("max_slope_deg").get<double>();
  q.weighted_slope_deg = j.at("weighted_slope_deg").get<double>();
  q.nodes = j.at("nodes").get<double>();
  q.dijkstra_time_ms = j.at("dijkstra_time_ms").get<double>();
  q.dijkstra_setup_ms = j.at("dijkstra_setup_ms").get<double>();
  q.dijkstra_nodes = j.at("dijkstra_nodes").get<double>();
  return q;
}

// Paper Table 2 (SICK-based LIDAR): mean and std per row.
const nlohmann::json kPaper = {
    {"5", {{"found", 82}, {"of", 94}, {"time_s", {13.8, 17.8}}, {"length_m", {6.3, 1.06}}, {"euclidean_m", {5.0, 0.1}},
           {"points", {10, 5.5}}, {"triangles", {7744, 2330}}, {"max_slope_deg", {27.2, 22.8}}, {"weighted_slope_deg", {1.8, 2.0}}}},
    {"10", {{"found", 68}, {"of", 94}, {"time_s", {25.4, 29.8}}, {"length_m", {12.70, 2.23}}, {"euclidean_m", {10.0, 0.0}},
            {"points", {14.5, 6.5}}, {"triangles", {7550, 1598}}, {"max_slope_deg", {34.8, 22.8}}, {"weighted_slope_deg", {1.3, 3.2}}}},
    {"astar_speedup", "3-6x"}};

ScanJob simulatedJob(const sim::World& world, const spatial::RayCaster& caster, std::uint64_t seed,
                     const terrain::ItmPipelineOptions& pipeline) {
  sim::Rng rng(seed);
  sim::LidarOptions lidar = sim::sensorPreset("sick360");
  lidar.seed = rng.next();
  const double x = rng.uniform(2, world.width_m - 2), y = rng.uniform(2, world.depth_m - 2), yaw = rng.uniform(0, 2 * M_PI);
  const Pose pose = sim::sensorPoseAt(caster, x, y, yaw, lidar.mast_height_m);
  const PolarScan scan = sim::simulateScan(caster, pose, lidar);
  terrain::ItmPipelineOptions p = pipeline;
  const terrain::ItmPipelineResult r = terrain::buildItmFromScan(scan, p);
  return {"sim", terrain::buildItm(terrain::worldFrameMesh(r.decimated)), Point(x, y, NAN), true, rng.next()};
}

ScanJob realJob(const std::string& file, std::uint64_t seed, const terrain::ItmPipelineOptions& pipeline) {
  const PolarScan scan = io::readScan(file);
  terrain::ItmPipelineOptions p = pipeline;
  const terrain::ItmPipelineResult r = terrain::buildItmFromScan(scan, p);
  ScanJob job{file, terrain::buildItm(r.decimated.mesh), Point(0, 0, NAN), false, seed};
  // The start moves from the origin to the nearest ground: as far as the blind spot reaches.
  // (the distance within which the nearest 1 % of the cells lie: stray returns off the
  // vehicle or a post next to the sensor do not count as ground).
  std::vector<double> d;
  for (const Point& c : job.itm.centroid) d.push_back(std::hypot(c.x(), c.y()));
  if (!d.empty()) {
    std::nth_element(d.begin(), d.begin() + d.size() / 100, d.end());
    job.snap_radius_m = d[d.size() / 100] + 5.0;
  }
  return job;
}

nlohmann::json summarize(const std::vector<Query>& qs, double distance, int scans) {
  std::vector<double> t, len, planned, euc, euc_snapped, pts, ms, ws, td, ratio_t, ratio_search, ratio_n;
  int found = 0;
  for (const Query& q : qs) {
    if (q.distance != distance || !q.ok) continue;
    ++found;
    t.push_back(q.time_ms);
    // From the requested start, as the rover drives it: the blind drive to a snapped start, then the plan.
    len.push_back(q.blind_m + q.length_m);
    planned.push_back(q.length_m);
    euc.push_back(q.euclidean_m);
    euc_snapped.push_back(q.euclidean_snapped_m);
    pts.push_back(q.points);
    ms.push_back(q.max_slope_deg);
    ws.push_back(q.weighted_slope_deg);
    td.push_back(q.dijkstra_time_ms);
    ratio_t.push_back(q.dijkstra_time_ms / std::max(1e-6, q.time_ms));
    // Each plan builds its own context; without that shared setup, the searches alone.
    ratio_search.push_back((q.dijkstra_time_ms - q.dijkstra_setup_ms) / std::max(1e-6, q.time_ms - q.setup_ms));
    ratio_n.push_back(q.dijkstra_nodes / std::max<double>(1, q.nodes));
  }
  auto ms_pair = [](const std::vector<double>& v) { const Stats s = stats(v); return nlohmann::json{s.mean, s.std}; };
  return {{"found", found}, {"of", scans}, {"time_ms", ms_pair(t)}, {"time_ms_median", stats(t).median},
          {"length_m", ms_pair(len)}, {"euclidean_m", ms_pair(euc)},
          {"length_planned_m", ms_pair(planned)}, {"euclidean_snapped_m", ms_pair(euc_snapped)}, {"points", ms_pair(pts)},
          {"max_slope_deg", ms_pair(ms)}, {"weighted_slope_deg", ms_pair(ws)},
          {"dijkstra_time_ms_median", stats(td).median}, {"dijkstra_over_astar_time_median", stats(ratio_t).median},
          {"dijkstra_over_astar_search_time_median", stats(ratio_search).median},
          {"dijkstra_over_astar_nodes_median", stats(ratio_n).median},
          {"length_over_euclidean", stats(len).mean / std::max(1e-9, stats(euc).mean)}};
}

/// One scan per unit (simulated ones first, then the real captures): its ITM, then its queries.
/// The queries of one process run one at a time (a mutex), so that two plans never share cores;
/// other units' ITMs may be built meanwhile.
class PlanningExperiment final : public SplitExperiment {
 public:
  explicit PlanningExperiment(PlanningExperimentOptions o) : o_(std::move(o)) {
    if (o_.scans < 0 || o_.distances.empty() || o_.attempts < 1) throw InvalidArgument("planning experiment: need scans, distances and attempts >= 1");
  }
  int unitCount() const override { return o_.scans + static_cast<int>(o_.real_scans.size()); }
  nlohmann::json runUnit(int i) const override;
  nlohmann::json merge(const std::vector<nlohmann::json>& units) const override;
  std::string format(const nlohmann::json& result) const override { return formatPlanningTable(result); }

 private:
  PlanningExperimentOptions o_;
  LazyMetWorld met_{o_.seed, o_.terrain};
  mutable std::mutex plan_mutex_;
};

nlohmann::json PlanningExperiment::runUnit(int i) const {
  const std::uint64_t seed = sim::hashCombine(o_.seed, 0x7AB1E2 + static_cast<std::uint64_t>(i));
  const bool real = i >= o_.scans;
  const sim::World* world = real ? nullptr : &met_.world();
  const ScanJob job = real ? realJob(o_.real_scans.at(static_cast<std::size_t>(i - o_.scans)), seed, o_.pipeline)
                           : simulatedJob(*world, met_.caster(), seed, o_.pipeline);
  nlohmann::json unit = {{"real", real}, {"cells", job.itm.cellCount()}, {"queries", nlohmann::json::array()},
                         {"per_scan", nlohmann::json::array()}};
  std::lock_guard<std::mutex> lock(plan_mutex_);
  sim::Rng rng(job.seed);
  for (double d : o_.distances) {
    Query q;
    q.real = real;
    q.distance = d;
    planning::PlanResult astar, dijkstra;
    int attempts = 1;
    for (; attempts <= o_.attempts; ++attempts) {
      // A destination at distance d inside the terrain; only unreachable ones count as attempts.
      Point goal;
      for (int draw = 0; draw < 1000; ++draw) {
        const double a = rng.uniform(0, 2 * M_PI);
        goal = Point(job.origin.x() + d * std::cos(a), job.origin.y() + d * std::sin(a), NAN);
        if (!job.inside_terrain ||
            (goal.x() > 0.5 && goal.y() > 0.5 && goal.x() < world->width_m - 0.5 && goal.y() < world->depth_m - 0.5))
          break;
      }
      planning::PlannerOptions po = o_.planner;
      po.start_snap_radius_m = std::max(po.start_snap_radius_m, job.snap_radius_m);
      po.algorithm = planning::SearchAlgorithm::astar;
      astar = planning::plan(job.itm, job.origin, goal, po);
      if (astar.status != planning::PlanStatus::ok) continue;
      po.algorithm = planning::SearchAlgorithm::dijkstra;
      dijkstra = planning::plan(job.itm, job.origin, goal, po);
      break;
    }
    q.ok = astar.status == planning::PlanStatus::ok;
    q.time_ms = astar.stats.time_ms;
    q.setup_ms = astar.stats.setup_ms;
    q.blind_m = astar.start_requested ? (astar.start - *astar.start_requested).norm() : 0.0;
    q.length_m = astar.stats.length_m;
    q.euclidean_m = astar.stats.euclidean_m;
    q.euclidean_snapped_m = astar.stats.euclidean_snapped_m;
    q.points = double(astar.waypoints.size());
    q.max_slope_deg = astar.stats.max_slope_deg;
    q.weighted_slope_deg = astar.stats.weighted_slope_deg;
    q.nodes = double(astar.stats.nodes_expanded);
    q.dijkstra_time_ms = dijkstra.stats.time_ms;
    q.dijkstra_setup_ms = dijkstra.stats.setup_ms;
    q.dijkstra_nodes = double(dijkstra.stats.nodes_expanded);
    unit["per_scan"].push_back({{"distance_m", d}, {"status", planning::statusName(astar.status)}, {"attempts", std::min(attempts, o_.attempts)},
                                {"snap_radius_m", job.snap_radius_m}, {"message", astar.message}, {"time_ms", astar.stats.time_ms},
                                {"length_m", astar.stats.length_m}, {"nodes_astar", astar.stats.nodes_expanded},
                                {"nodes_dijkstra", dijkstra.stats.nodes_expanded}});
    unit["queries"].push_back(toJson(q));
  }
  return unit;
}

nlohmann::json PlanningExperiment::merge(const std::vector<nlohmann::json>& units) const {
  nlohmann::json out = {{"seed", o_.seed}, {"scans_simulated", o_.scans}, {"real_scans", o_.real_scans},
                        {"cost", planning::costKindName(o_.planner.cost)}, {"paper", kPaper}, {"rows", nlohmann::json::array()}};
  std::vector<Query> sim_q, real_q;
  std::vector<double> tris_sim;
  nlohmann::json per_scan = nlohmann::json::array();
  for (const nlohmann::json& u : units) {
    if (!u.at("real").get<bool>()) tris_sim.push_back(u.at("cells").get<double>());
    for (const nlohmann::json& q : u.at("queries")) (q.at("real").get<bool>() ? real_q : sim_q).push_back(queryFromJson(q));
    per_scan.push_back(u.at("per_scan"));
  }
  out["triangles"] = {stats(tris_sim).mean, stats(tris_sim).std};
  for (double d : o_.distances) {
    nlohmann::json row = summarize(sim_q, d, o_.scans);
    row["triangles"] = out["triangles"];
    if (!o_.real_scans.empty()) row["real"] = summarize(real_q, d, static_cast<int>(o_.real_scans.size()));
    row["distance_m"] = d;
    out["rows"].push_back(row);
  }
  out["per_scan"] = per_scan;
  return out;
}

}  // namespace

std::unique_ptr<SplitExperiment> planningExperiment(const PlanningExperimentOptions& options) {
  return std::make_unique<PlanningExperiment>(options);
}

nlohmann::json runPlanningExperiment(const PlanningExperimentOptions& o, const std::function<void(int, int)>& progress) {
  return runSplitExperiment(*planningExperiment(o), [&](int done, int total, const nlohmann::json&) {
    if (progress) progress(done, total);
  });
}

std::string formatPlanningTable(const nlohmann::json& r) {
  std::ostringstream s;
  char line[512];
  s << "Table 2 re-run: " << r["scans_simulated"] << " simulated sick360 scans, cost " << r["cost"].get<std::string>()
    << ", world seed " << r["seed"] << "   (ours | paper)\n";
  std::snprintf(line, sizeof line, "%-12s %7s %17s %15s %15s %13s %15s %13s %15s\n", "", "found", "time", "path length",
                "euclidean", "path points", "triangles", "max slope", "weighted slope");
  s << line;
  for (const auto& row : r["rows"]) {
    const std::string key = std::to_string(static_cast<int>(row["distance_m"].get<double>()));
    if (!r["paper"].contains(key)) continue;
    const auto& p = r["paper"][key];
    for (int k = 0; k < 2; ++k) {
      const char* what = k == 0 ? "mean" : "std";
      std::snprintf(line, sizeof line, "%-12s %7s %8.3fs|%6.1fs %6.2f|%6.2fm %6.2f|%6.2fm %5.1f|%5.1f %7.0f|%6.0f %5.1f|%5.1f° %5.1f|%5.1f°\n",
                    (key + " m (" + what + ")").c_str(),
                    k == 0 ? (std::to_string(row["found"].get<int>()) + "/" + std::to_string(row["of"].get<int>())).c_str() : "",
                    row["time_ms"][k].get<double>() / 1000, p["time_s"][k].get<double>(), row["length_m"][k].get<double>(),
                    p["length_m"][k].get<double>(), row["euclidean_m"][k].get<double>(), p["euclidean_m"][k].get<double>(),
                    row["points"][k].get<double>(), p["points"][k].get<double>(), row["triangles"][k].get<double>(),
                    p["triangles"][k].get<double>(), row["max_slope_deg"][k].get<double>(), p["max_slope_deg"][k].get<double>(),
                    row["weighted_slope_deg"][k].get<double>(), p["weighted_slope_deg"][k].get<double>());
      s << line;
    }
    std::snprintf(line, sizeof line, "  paper found %d/%d; path / straight line %.2f (paper 1.25); A* median %.1f ms, Dijkstra %.1f ms: "
                  "%.2fx faster (%.2fx without the per-ITM setup both share), %.2fx fewer cells expanded (paper 3-6x)\n",
                  p["found"].get<int>(), p["of"].get<int>(), row["length_over_euclidean"].get<double>(), row["time_ms_median"].get<double>(),
                  row["dijkstra_time_ms_median"].get<double>(), row["dijkstra_over_astar_time_median"].get<double>(),
                  row["dijkstra_over_astar_search_time_median"].get<double>(), row["dijkstra_over_astar_nodes_median"].get<double>());
    s << line;
    if (row.contains("real")) {
      const auto& q = row["real"];
      std::snprintf(line, sizeof line, "  real captures: found %d/%d, time %.3f s, length %.2f m, straight %.2f m, %.1f points\n",
                    q["found"].get<int>(), q["of"].get<int>(), q["time_ms"][0].get<double>() / 1000, q["length_m"][0].get<double>(),
                    q["euclidean_m"][0].get<double>(), q["points"][0].get<double>());
      s << line;
    }
  }
  return s.str();
}

}  // namespace itmnav::experiments
