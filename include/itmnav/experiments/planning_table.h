// Paper §9.1 / Table 2 re-run: for each scan (simulated sick360 scans across the emulated
// terrain, plus any real captures), start at the scan origin, destinations drawn at 5 m and
// 10 m, up to 3 attempts when unreachable; statistics of the paths in the paper's layout,
// and A* against Dijkstra on the same queries.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "itmnav/experiments/split_experiment.h"
#include "itmnav/planning/planner.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::experiments {

struct PlanningExperimentOptions {
  int scans = 94;
  std::vector<double> distances = {5.0, 10.0};
  int attempts = 3;
  std::uint64_t seed = 1;                  ///< world, scan positions, noise and destinations
  std::vector<std::string> real_scans;     ///< files itmnav reads; planned in the sensor frame
  sim::TerrainOptions terrain;
  terrain::ItmPipelineOptions pipeline;
  planning::PlannerOptions planner;
};

/// One unit per scan (simulated first, then the real captures), the world built once per process.
std::unique_ptr<SplitExperiment> planningExperiment(const PlanningExperimentOptions& options);
nlohmann::json runPlanningExperiment(const PlanningExperimentOptions& options,
                                     const std::function<void(int done, int total)>& progress = {});
std::string formatPlanningTable(const nlohmann::json& result);

}  // namespace itmnav::experiments
