// The pipeline configuration: one YAML section per Options struct, keys named as the fields.
//
//   terrain: { width_m: 60, cell_m: 0.05, rock_density_scale: 1.5 }   # sim::TerrainOptions
//   lidar:   { mast_height_m: 1.0, range_noise_m: 0.02 }              # sim::LidarOptions
//   triangulation: { method: auto }                                   # terrain::TriangulationOptions
//   filters: { min_range_ratio: 0.8 }                                 # terrain::FilterOptions
//   decimation: { max_error_m: 0.015, target_ratio: 0.95 }            # terrain::DecimationOptions
//   rover:   { footprint_radius_m: 0.4, theta_max_deg: 20 }           # planning::RoverModel
//   planner: { smoothing: greedy, start_snap_radius_m: 1.5 }          # planning::PlannerOptions (local; not its rover)
//   global_planner: { cost: slope }                                   # planning::PlannerOptions (the mission's global path)
//   segmentation: { open_range_m: 8 }                                 # navigation::SegmentationOptions
//   controller: { max_speed: 0.3 }                                    # navigation::ControllerOptions
//   odometry: { compass_at_rest: false }                              # estimation::OdometryOptions
//   odometry_noise: { sigma_along: 0.05 }                             # estimation::OdometryNoise
//   mission: { goal_tolerance_m: 0.3, max_drive_m: 4 }                # navigation::MissionOptions (its scalars)
//   rover_sim: { slip_straight: 0.03, gyro_bias_rad_s: 0.001 }        # sim::RoverSimOptions (not its seed)
//   localizer: { voxel_m: 0.1, min_fitness: 0.3 }                    # navigation::ScanLocalizerOptions (not its ICP)
//   icp: { max_distance_m: 0.5, covariance_inflation: 4 }             # registration::IcpOptions (the mission's localizer)
//
// Unknown sections or keys, and values of the wrong type, are ConfigErrors naming the file and key.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "itmnav/experiments/sim_mission.h"
#include "itmnav/navigation/mission.h"
#include "itmnav/planning/rover.h"
#include "itmnav/sim/rover_sim.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::cli {

struct PipelineConfig {
  std::string file;  ///< where it came from, for messages; empty for defaults
  sim::TerrainOptions terrain;
  YAML::Node lidar;  ///< applied over the sensor preset chosen at run time
  terrain::ItmPipelineOptions itm;  ///< sections triangulation, filters, decimation
  planning::RoverModel rover;       ///< section rover
  /// Sections planner, global_planner, segmentation, controller, odometry, odometry_noise and
  /// mission; `itm` copied in. The rover model is applied by the command (a --rover file may
  /// override it).
  navigation::MissionOptions mission;
  sim::RoverSimOptions rover_sim;   ///< section rover_sim
};

/// A rover file: a flat mapping of RoverModel keys applied over `rover`; returns `rover` when
/// `path` is empty. Unknown keys and out-of-range values are ConfigErrors naming file and key.
planning::RoverModel loadRover(const std::string& path, planning::RoverModel rover = {});

/// Defaults when `path` is empty.
PipelineConfig loadConfig(const std::string& path);
/// The same from a YAML document already in memory (the Python bindings build one from keyword
/// arguments); `where` names it in messages.
PipelineConfig configFromYaml(const YAML::Node& root, const std::string& where);
/// A rover mapping (as in a rover file) applied over `rover`, checked.
planning::RoverModel roverFromYaml(const YAML::Node& root, planning::RoverModel rover, const std::string& where);
/// The keys a section takes (its struct's fields), sorted.
std::vector<std::string> configSectionKeys(const std::string& section);
/// The simulated mission's options from the configuration, a rover model and the rover's seed.
experiments::SimMissionOptions simMissionOptions(const PipelineConfig& config, const planning::RoverModel& rover, std::uint64_t seed);
/// The same with the rover from a file (empty: the configuration's rover section).
experiments::SimMissionOptions simMissionOptions(const PipelineConfig& config, const std::string& rover_file, std::uint64_t seed);
/// The preset `sensor` with the config's `lidar:` section applied over it.
sim::LidarOptions lidarOptions(const PipelineConfig& config, const std::string& sensor);

}  // namespace itmnav::cli
