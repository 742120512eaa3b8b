// Scan merging in simulation (paper Fig. 14), against the truth: pairs of sick360 scans 3-6 m
// apart on the emulated terrain, the second registered onto the first from an odometry-like
// guess and the two merged into one ITM at the registered pose. Reports the shadow area near the
// first scan's sensor before and after, the area of merged surface over ground neither scan saw
// (measured by sampling, independently of the merge's own test), the bound and the time.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "itmnav/experiments/split_experiment.h"
#include "itmnav/navigation/scan_localizer.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::experiments {

struct MergingExperimentOptions {
  int pairs = 20;
  std::uint64_t seed = 1;
  double min_baseline_m = 3, max_baseline_m = 6;  ///< the pair's distance, uniform between
  double radius_m = 10;                           ///< shadow area counted within this of the first sensor
  double init_error_m = 0.3, init_error_deg = 3;  ///< the registration's initial guess (as the registration experiment)
  double sample_step_m = 0.02;                    ///< grid of the area measurements
  sim::TerrainOptions terrain;
  sim::LidarOptions lidar = sim::sensorPreset("sick360");
  terrain::ItmPipelineOptions pipeline;
  navigation::ScanLocalizerOptions localizer;
};

/// One unit per pair, the world built once per process.
std::unique_ptr<SplitExperiment> mergingExperiment(const MergingExperimentOptions& options);
std::string formatMergingExperiment(const nlohmann::json& result);

}  // namespace itmnav::experiments
