// Scan matching in simulation, against the truth: pairs of sick360 scans `baseline_m` apart on
// the emulated terrain (the distance between a mission's legs), the second registered onto the
// first from an initial guess off the truth by an odometry-like error, with the options the
// mission's localizer uses. Reports how often the match lands within 5 cm and 0.5 degrees, the
// errors, the time, and whether the covariance is consistent with the errors (normalised
// estimation error squared: 6 on average when it is; the inflation that would make it so).
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "itmnav/experiments/split_experiment.h"
#include "itmnav/navigation/scan_localizer.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"

namespace itmnav::experiments {

struct RegistrationExperimentOptions {
  int pairs = 50;
  std::uint64_t seed = 1;
  double baseline_m = 5;          ///< distance between the two scans' positions
  double init_error_m = 0.3;      ///< sigma of the initial guess's x and y error (z: a third)
  double init_error_deg = 3;      ///< sigma of its yaw error (roll, pitch: a third)
  sim::TerrainOptions terrain;
  sim::LidarOptions lidar = sim::sensorPreset("sick360");
  navigation::ScanLocalizerOptions localizer;  ///< voxel size and ICP options, as in a mission
};

/// One unit per pair, the world built once per process.
std::unique_ptr<SplitExperiment> registrationExperiment(const RegistrationExperimentOptions& options);
std::string formatRegistrationExperiment(const nlohmann::json& result);

}  // namespace itmnav::experiments
