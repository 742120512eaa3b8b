// Paper Table 1 re-run: simulated sick360 and ilris3d scans from positions across the emulated
// terrain, decimated to 80/90/95 % under the error bound; means and standard deviations of the
// points and triangles kept and of the real decimation ratios, beside the paper's numbers.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "itmnav/experiments/split_experiment.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::experiments {

struct DecimationExperimentOptions {
  int sick_scans = 100;
  int ilris_scans = 90;
  std::vector<double> targets = {0.80, 0.90, 0.95};
  std::uint64_t seed = 1;           ///< world seed; scan positions and noise derive from it
  sim::TerrainOptions terrain;
  terrain::ItmPipelineOptions pipeline;  ///< decimation.max_error_m = 0.015 by default
};

/// Per sensor and target: mean/std of points and triangles out and of the real ratios.
/// Points are counted against the scan's returns, triangles against the filtered mesh the
/// decimator receives. `progress` (optional) is called with the number of scans done.
/// One unit per scan (sick360 first), the world built once per process.
std::unique_ptr<SplitExperiment> decimationExperiment(const DecimationExperimentOptions& options);
nlohmann::json runDecimationExperiment(const DecimationExperimentOptions& options,
                                       const std::function<void(int done, int total)>& progress = {});

/// The table in the paper's layout, ours beside the paper's.
std::string formatDecimationTable(const nlohmann::json& result);

}  // namespace itmnav::experiments
