// Planning on scan ITMs, same ITMs and queries for every variant, medians printed:
//   A* against Dijkstra (the paper: A* 3-6x faster), binned footprints against the exact
//   cell-by-cell definition (the straightforward implementation), on a full-resolution ITM
//   (~220k triangles), our bounded ITM (1.5 cm both ways) and a coarse one (~11k triangles).
// Usage: bench_planning [--queries N] [--exact-full] [--itm full|bounded|coarse] [--variant NAME] [--area-term F] [--ka K] [--repeat N] [--json FILE]
//   Scans: sick360 on the MET preset (seed 1) at three positions; goals at 5 m and 10 m from
//   the scan origin, drawn with a fixed seed and kept when A* reaches them.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "itmnav/planning/planner.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/random.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/itm.h"
#include "itmnav/terrain/scan_to_itm.h"

using namespace itmnav;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Case {
  std::string name;
  terrain::Itm itm;
  Point origin;
};

struct Variant {
  std::string name;
  planning::SearchAlgorithm algorithm;
  bool exact;
};

}  // namespace

int main(int argc, char** argv) {
  int queries = 8;
  bool exact_full = false;
  std::string json_out, only, only_variant;
  planning::AreaTerm area = planning::AreaTerm::shape;
  double ka = 2.0;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--queries") && i + 1 < argc) queries = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--exact-full")) exact_full = true;
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_out = argv[++i];
    else if (!std::strcmp(argv[i], "--itm") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--variant") && i + 1 < argc) only_variant = argv[++i];
    else if (!std::strcmp(argv[i], "--area-term") && i + 1 < argc) area = planning::parseAreaTerm(argv[++i]);
    else if (!std::strcmp(argv[i], "--ka") && i + 1 < argc) ka = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_planning [--queries N] [--exact-full] [--itm full|bounded|coarse] [--variant NAME] [--area-term F] [--ka K] [--repeat N] [--json FILE]\n");
      return 2;
    }
  }
  const sim::World world = sim::makeMetWorld(1);
  const spatial::RayCaster caster(world.mesh);
  std::vector<Case> cases;
  const std::array<std::array<double, 2>, 3> spots = {{{30, 15}, {20, 8}, {45, 20}}};
  for (const auto& at : spots) {
    sim::LidarOptions lidar = sim::sensorPreset("sick360");
    const PolarScan scan = sim::simulateScan(caster, sim::sensorPoseAt(caster, at[0], at[1], 0.3, lidar.mast_height_m), lidar);
    struct Setting {
      const char* name;
      double target, error;
      bool both;
    };
    for (const Setting& s : {Setting{"full", 0.0, 0.015, true}, Setting{"bounded 1.5cm", 0.95, 0.015, true}, Setting{"coarse 5cm", 0.95, 0.05, false}}) {
      terrain::ItmPipelineOptions p;
      p.decimation.target_ratio = s.target;
      p.decimation.max_error_m = s.error;
      p.decimation.bound = s.both ? terrain::DecimationBound::both : terrain::DecimationBound::points;
      const auto r = terrain::buildItmFromScan(scan, p);
      cases.push_back({s.name, terrain::buildItm(terrain::worldFrameMesh(r.decimated)), Point(at[0], at[1], NAN)});
    }
  }
  const std::vector<Variant> variants = {{"A* binned", planning::SearchAlgorithm::astar, false},
                                         {"Dijkstra binned", planning::SearchAlgorithm::dijkstra, false},
                                         {"A* exact", planning::SearchAlgorithm::astar, true},
                                         {"Dijkstra exact", planning::SearchAlgorithm::dijkstra, true}};
  nlohmann::json out = nlohmann::json::array();
  std::printf("threads: 1 (planning is serial; the ITMs are built beforehand on TBB's default)\n");
  std::printf("%-14s %5s %8s %-16s %10s %10s %12s %8s\n", "ITM", "goal", "cells", "variant", "query ms", "setup ms", "expanded", "found");
  for (const std::string name : {"full", "bounded 1.5cm", "coarse 5cm"}) {
    if (!only.empty() && name.rfind(only, 0) != 0) continue;
    for (double d : {5.0, 10.0}) {
      // The same goals for every variant: drawn per scan, kept when A* (binned) reaches them.
      std::vector<std::pair<const Case*, Point>> goals;
      const int per_scan = (queries + static_cast<int>(spots.size()) - 1) / static_cast<int>(spots.size());
      for (const Case& c : cases) {
        if (c.name != name) continue;
        sim::Rng rng(sim::hashCombine(7, static_cast<std::uint64_t>(c.origin.x() * 100 + d)));
        int kept = 0;
        for (int tries = 0; tries < 60 && kept < per_scan; ++tries) {
          const double a = rng.uniform(0, 2 * M_PI);
          const Point g(c.origin.x() + d * std::cos(a), c.origin.y() + d * std::sin(a), NAN);
          if (planning::plan(c.itm, c.origin, g).status != planning::PlanStatus::ok) continue;
          goals.emplace_back(&c, g);
          ++kept;
        }
      }
      double astar_ms = NAN, dijkstra_ms = NAN, astar_n = NAN, dijkstra_n = NAN, cells = 0;
      for (const Variant& v : variants) {
        if (v.exact && name == "full" && !exact_full) continue;
        if (!only_variant.empty() && v.name != only_variant) continue;
        std::vector<double> q, s, n;
        int found = 0;
        for (const auto& [c, g] : goals) {
          planning::PlannerOptions o;
          o.algorithm = v.algorithm;
          o.rover.exact_footprint = v.exact;
          o.area_term = area;
          o.rover.ka = ka;
          planning::PlanResult r;
          for (int k = 0; k < repeat; ++k) {
            r = planning::plan(c->itm, c->origin, g, o);  // a fresh context: nothing cached
            q.push_back(r.stats.time_ms - r.stats.setup_ms);
          }
          s.push_back(r.stats.setup_ms);
          n.push_back(double(r.stats.nodes_expanded));
          found += r.status == planning::PlanStatus::ok;
          cells = double(c->itm.cellCount());
        }
        std::printf("%-14s %4.0fm %8.0f %-16s %10.2f %10.2f %12.0f %5d/%zu\n", name.c_str(), d, cells, v.name.c_str(), median(q), median(s),
                    median(n), found, goals.size());
        out.push_back({{"itm", name}, {"goal_m", d}, {"cells", cells}, {"variant", v.name}, {"query_ms_median", median(q)},
                       {"setup_ms_median", median(s)}, {"expanded_median", median(n)}, {"found", found}, {"queries", goals.size()}});
        if (v.name == "A* binned") astar_ms = median(q), astar_n = median(n);
        if (v.name == "Dijkstra binned") dijkstra_ms = median(q), dijkstra_n = median(n);
      }
      std::printf("%-14s %4.0fm   Dijkstra / A*: %.2fx the time, %.2fx the cells expanded\n", name.c_str(), d, dijkstra_ms / astar_ms,
                  dijkstra_n / astar_n);
    }
  }
  if (!json_out.empty()) std::ofstream(json_out) << out.dump(2) << "\n";
  return 0;
}
