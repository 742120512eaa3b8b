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

/// Receives one mission of the experiment while it runs (the CLI writes it into a mission folder).
class MissionRecorder {
 public:
  virtual ~MissionRecorder() = default;
  virtual void leg(const navigation::Leg& leg, const Pose& truth) = 0;
  virtual void finish(const SimMissionResult& result) = 0;
};
/// Called as each unit starts, with its index, the world, start and goal and the mission's
/// options (which keep each leg's ITM for the recorder); may return null (nothing recorded).
using MissionRecorderFactory = std::function<std::unique_ptr<MissionRecorder>(
    int unit, const sim::World& world, const spatial::RayCaster& caster, const Point& from, const Point& to,
    const SimMissionOptions& options)>;

struct MissionsExperimentOptions {
  int count = 20;
  std::uint64_t seed = 1;
  double min_distance_m = 40;
  std::string dem_file;        ///< empty: the emulated terrain (MET preset); else a world built from this DEM
  sim::TerrainOptions terrain;
  SimMissionOptions mission;
  MissionRecorderFactory recorder;  ///< optional: every mission also goes to a recorder
};

/// One unit per mission (the world and every start/goal pair drawn once per process).
std::unique_ptr<SplitExperiment> missionsExperiment(const MissionsExperimentOptions& options);
nlohmann::json runMissionsExperiment(const MissionsExperimentOptions& options, const UnitProgress& progress = {});
std::string formatMissionsExperiment(const nlohmann::json& result);

}  // namespace itmnav::experiments
