// The over-the-horizon mission executive (paper §3, §6, §7): global path on the global map,
// then, leg after leg, scan -> ITM -> way-point -> local plan -> drive, until the goal or a
// clear failure. Talks to the rover only through RoverInterface; never sees ground truth.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "itmnav/core/dem.h"
#include "itmnav/core/rover_interface.h"
#include "itmnav/estimation/odometry.h"
#include "itmnav/navigation/path_follower.h"
#include "itmnav/navigation/segmentation.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::navigation {

struct MissionOptions {
  terrain::ItmPipelineOptions itm;          ///< scan -> ITM (verification off by default here)
  planning::PlannerOptions local;           ///< footprint cost, A*, funnel
  planning::PlannerOptions global;          ///< distance-and-slope cost on the global map
  SegmentationOptions segmentation;
  ControllerOptions controller;
  estimation::OdometryOptions odometry;
  double goal_tolerance_m = 0.5;            ///< the executive stops when its estimate is this close
  int max_legs = 60;
  double control_dt_s = 0.1;
  double max_leg_time_s = 180;
  double rest_s = 1.0;                      ///< standing still before each scan (compass, levelling)
  /// Stop and scan again after this much of a local path: far returns are sparse, so a rock
  /// 9 cm tall seen from 8 m can show only 6 cm of itself; seen again from closer, it is whole.
  double max_drive_m = 5.0;
  /// Added to the local planner's footprint radius: odometry drifts between scans (~2 % of
  /// `max_drive_m`), and a rover turning in place at a re-scan stop 0.6 m from a 26 cm rock,
  /// 0.75 m away in its plan, clipped it (its body reaches 0.42 m from its centre).
  double drift_margin_m = 0.1;
  bool keep_itms = true;                    ///< keep each leg's ITM (world frame) in the result

  MissionOptions();
};

struct Leg {
  int index = 0;
  Point start_estimate = Point::Zero();
  WaypointChoice choice;
  std::size_t scan_returns = 0, itm_triangles = 0;
  double itm_ms = 0;
  TriangleMesh itm;                    ///< world frame (estimated pose), when kept
  std::vector<Point> driven_estimate;  ///< odometry during the leg
  std::string outcome;                 ///< "arrived", "way-point reached", "timeout", or the halt reason
};

struct MissionResult {
  bool arrived = false;                ///< the executive believes it is at the goal
  std::string outcome;
  planning::PlanResult global_plan;
  std::vector<Leg> legs;
  std::vector<Point> odometry_track;
  double odometry_distance_m = 0;
  Pose final_estimate = Pose::Identity();
};

/// The global planner's options: `global`, with the acceptable slope no steeper than the
/// rover's climb limit (a global path the local planner would refuse is no guide).
planning::PlannerOptions globalPlannerOptions(const MissionOptions& options);

/// Runs a mission from `initial` (the rover's known start pose) to `goal` over `global_map`.
/// `on_leg` (optional) is called after each leg.
MissionResult runMission(RoverInterface& rover, const Dem& global_map, const Pose& initial, const Point& goal,
                         const MissionOptions& options = {}, const std::function<void(const Leg&)>& on_leg = {});

}  // namespace itmnav::navigation
