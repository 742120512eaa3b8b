// The pipeline configuration: one YAML section per Options struct, keys named as the fields.
//
//   terrain: { width_m: 60, cell_m: 0.05, rock_density_scale: 1.5 }   # sim::TerrainOptions
//   lidar:   { mast_height_m: 1.0, range_noise_m: 0.02 }              # sim::LidarOptions
//
// Unknown sections or keys, and values of the wrong type, are ConfigErrors naming the file and key.
#pragma once

#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"

namespace itmnav::cli {

struct PipelineConfig {
  std::string file;  ///< where it came from, for messages; empty for defaults
  sim::TerrainOptions terrain;
  YAML::Node lidar;  ///< applied over the sensor preset chosen at run time
};

/// Defaults when `path` is empty.
PipelineConfig loadConfig(const std::string& path);
/// The preset `sensor` with the config's `lidar:` section applied over it.
sim::LidarOptions lidarOptions(const PipelineConfig& config, const std::string& sensor);

}  // namespace itmnav::cli
