// Paper §9 as experiments in simulation:
//  - odometry: closed-loop trajectories (rectangles of varying size and place), the rover
//    following them on odometry alone; error = distance between the estimated and the true
//    final position, as % of the distance travelled (paper: 2.19 % +- 2.25 %, 29 runs).
//  - missions: random start/goal pairs at least `min_distance_m` apart; success rate,
//    collisions, tip-overs, final error, distance against the straight line.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "itmnav/experiments/sim_mission.h"
#include "itmnav/experiments/split_experiment.h"

namespace itmnav::experiments {

struct OdometryExperimentOptions {
  int runs = 29;
  std::uint64_t seed = 1;
  double min_side_m = 3, max_side_m = 12;
  sim::TerrainOptions terrain;
  sim::RoverSimOptions rover;
  navigation::ControllerOptions controller;
  estimation::OdometryOptions odometry;
};

nlohmann::json runOdometryExperiment(const OdometryExperimentOptions& options);
std::string formatOdometryExperiment(const nlohmann::json& result);

struct MissionsExperimentOptions {
  int count = 20;
  std::uint64_t seed = 1;
  double min_distance_m = 40;
  std::string dem_file;        ///< empty: the emulated terrain (MET preset); else a world built from this DEM
  sim::TerrainOptions terrain;
  SimMissionOptions mission;
};

/// One unit per mission (the world and every start/goal pair drawn once per process).
std::unique_ptr<SplitExperiment> missionsExperiment(const MissionsExperimentOptions& options);
nlohmann::json runMissionsExperiment(const MissionsExperimentOptions& options, const UnitProgress& progress = {});
std::string formatMissionsExperiment(const nlohmann::json& result);

}  // namespace itmnav::experiments
