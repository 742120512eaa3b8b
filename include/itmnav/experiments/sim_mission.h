// A mission driven in simulation: the executive (navigation) joined to the simulated rover
// (sim), and the ground-truth report the executive never sees: true final error, distance
// travelled, collisions, tip-overs, odometry error.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "itmnav/navigation/mission.h"
#include "itmnav/sim/rover_sim.h"

namespace itmnav::experiments {

struct SimMissionOptions {
  navigation::MissionOptions mission;
  sim::RoverSimOptions rover;
  sim::LidarOptions lidar = sim::sensorPreset("sick360");
  /// `reached`: the executive arrived and the true position is within reach_tolerance_m plus
  /// reach_drift_fraction of the distance travelled of the goal. The executive navigates on
  /// odometry alone, as the paper's rover did; the default drift allowance is the paper's
  /// odometry error at one sigma, 2.19 % + 2.25 %.
  double reach_tolerance_m = 0.5;
  double reach_drift_fraction = 0.0444;
};

struct SimMissionResult {
  navigation::MissionResult mission;
  std::vector<Point> true_track;
  /// reached, within_0_5_m / within_1_m / within_2_m (true final xy distance to the goal, arrived
  /// or not), final_heading_error_deg, final_error_m, distance_travelled_m, n_scans, collisions,
  /// tipovers, odometry_error_m, ...
  nlohmann::json summary;
};

/// Start heading: towards the goal. `on_leg` gets each leg and the rover's true pose; the maps
/// go into `maps` when given (navigation::runMission).
SimMissionResult runSimulatedMission(const sim::World& world, const spatial::RayCaster& caster, const Point& from, const Point& to,
                                     const SimMissionOptions& options = {},
                                     const std::function<void(const navigation::Leg&, const Pose& truth)>& on_leg = {},
                                     navigation::MapStore* maps = nullptr);

/// mission.json's content (without the per-leg meshes): the summary, the global path, per-leg
/// way-point, local path and plan time, the true and odometry tracks.
/// One leg as mission.json's "legs" entries (and the lines of a mission's legs.jsonl) hold it.
nlohmann::json legJson(const navigation::Leg& leg);
nlohmann::json missionJson(const SimMissionResult& result);

}  // namespace itmnav::experiments
