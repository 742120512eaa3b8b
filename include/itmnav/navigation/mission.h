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
#include "itmnav/estimation/pose_source.h"
#include "itmnav/navigation/map_store.h"
#include "itmnav/navigation/path_follower.h"
#include "itmnav/navigation/scan_localizer.h"
#include "itmnav/navigation/segmentation.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::navigation {

/// Where the executive's pose comes from between legs: odometry alone (the paper's rover),
/// odometry corrected by registering each scan against the previous one (ScanLocalizer), or that
/// and each scan registered against the global map too (scans_global: the drift scan-to-scan
/// matching cannot remove).
enum class Localization { odometry, scans, scans_global };
const char* localizationName(Localization localization);
/// "odometry", "scans" or "scans+global"; InvalidArgument otherwise.
Localization parseLocalization(const std::string& name);

struct MissionOptions {
  terrain::ItmPipelineOptions itm;          ///< scan -> ITM (verification off by default here)
  planning::PlannerOptions local;           ///< footprint cost, A*, funnel
  planning::PlannerOptions global;          ///< distance-and-slope cost on the global map
  SegmentationOptions segmentation;
  ControllerOptions controller;
  estimation::OdometryOptions odometry;
  double goal_tolerance_m = 0.5;            ///< the executive stops when its estimate is this close
  /// The path follower's tolerance on the leg that ends at the goal (other legs: the
  /// controller's own, 0.15 m): with scan matching the estimate is good to a few centimetres,
  /// and stopping 15 cm short was most of the final error.
  double goal_approach_tolerance_m = 0.05;
  /// When no cell near the goal may be stood on (the goal on a rock, say), the executive stops
  /// once its estimate is this close: "arrived as close as is safe". The default is the
  /// way-point search radius (1.0 m) plus `goal_tolerance_m`.
  double near_goal_radius_m = 1.5;
  int max_legs = 60;
  double control_dt_s = 0.1;
  double max_leg_time_s = 180;
  double rest_s = 1.0;                      ///< standing still before each scan (compass, levelling)
  /// Stop and scan again after this much of a local path when the scan's resolution cannot be
  /// checked (max_resolved_drive_m off, an unorganized scan, a cost other than the footprint's):
  /// far returns are sparse, so a rock 9 cm tall seen from 8 m can show only 6 cm of itself;
  /// seen again from closer, it is whole.
  double max_drive_m = 5.0;
  /// Otherwise a leg drives at least min_drive_m, then on as far as its route lies on ground the
  /// scan resolved, up to max_resolved_drive_m: every footprint's roughness plus the height a
  /// rock's top could hide between two rows of the scan there, (range + footprint radius) *
  /// tan(elevation step), within the rover's roughness limit (navigation/resolved_drive.h).
  /// A stop is moved back to where the body can turn on the spot. max_resolved_drive_m <=
  /// min_drive_m: off (max_drive_m), the default for now. With 9 m, on MET: 4.9-5.2 m travelled
  /// per scan instead of 4.1-4.3, 240 of 240 missions within 0.5 m, no collision; on the HiRISE
  /// DEM's rougher ground most legs stop after 2 m and 5 of 10 missions arrive, against 8 (README,
  /// "Fewer stops").
  double min_drive_m = 2.0;
  double max_resolved_drive_m = 0;
  /// Added to the local planner's footprint radius: odometry drifts between scans (~2 % of
  /// `max_drive_m`), and a rover turning in place at a re-scan stop 0.6 m from a 26 cm rock,
  /// 0.75 m away in its plan, clipped it (its body reaches 0.42 m from its centre).
  double drift_margin_m = 0.1;
  /// Polled before each leg; when it returns true the mission ends as `interrupted`.
  std::function<bool()> stop_requested;
  /// Keep each leg's scan in its Leg until `on_leg` has seen it, then drop it (the map store keeps its own).
  bool keep_scans = false;
  bool keep_itms = true;                    ///< keep each leg's map (sensor frame + pose) in the result
  /// When the rover's own spot lies in the scan's blind spot (its plan starts this far off or
  /// more), plan again on this scan's ITM merged with the newest earlier map covering the spot
  /// (terrain/scan_merge.h), which saw it from afar, and keep that plan when it starts nearer
  /// the rover. 0: never (the start is snapped and driven to blind). Only with scan matching
  /// (Localization::scans, scans_global): maps placed by odometry alone disagree by centimetres
  /// where they meet (merged, 20 MET missions had 2 collisions).
  double merge_when_snapped_m = 0.25;
  /// > 0 (default 3 m): only this much of both maps around the rover is merged (both cropped to
  /// it, not decimated), and a plan on that patch from the rover to where the first plan leaves
  /// it replaces the start of the first. 0: all of both maps are merged (decimated) and the
  /// way-point chosen again on them, four times the merge's time (README, "Scan matching").
  double merge_radius_m = 3;
  /// With scan matching: when the estimate says the rover has arrived, it scans once more and
  /// re-localizes, and has arrived only if the corrected estimate is still within
  /// goal_tolerance_m (otherwise the leg goes on from there, on that scan). The last leg's
  /// odometry drift (up to 1.4 degrees of heading over 5 m) is then not in the final estimate.
  bool confirm_arrival = true;
  /// With confirm_arrival: when the corrected estimate is more than this from the goal (the
  /// last leg stopped by its odometry, which the scan has since corrected by 0.1-0.2 m), the
  /// rover drives the rest straight to the goal (or to the nearest safe cell the last leg
  /// aimed at) and stops there without another scan: the drive is short, its odometry drift
  /// millimetres. 0: the mission ends where the scan was taken.
  double arrival_correction_m = 0.05;
  /// Scan matching by default: on MET, 118 of 120 missions end within 0.5 m of the goal with it,
  /// 0 of 20 on odometry alone (the paper's; Localization::odometry).
  Localization localization = Localization::scans;
  ScanLocalizerOptions localizer;

  MissionOptions();
};

/// How a leg ended.
enum class LegOutcome {
  goal_reached, waypoint_reached, rescan, timeout, safety_stop, no_waypoint,
  arrival_confirmed,  ///< a scan on arrival (MissionOptions::confirm_arrival), no drive
  arrival_corrected   ///< a scan on arrival, then the rest of the way on its corrected estimate (arrival_correction_m)
};
/// How a mission ended. The `arrived*` outcomes are the executive's belief (its estimate).
enum class MissionOutcome {
  arrived,                   ///< the estimate within goal_tolerance_m of the goal
  arrived_nearest_safe,      ///< the goal was off limits; at the nearest cell the rover may stand on
  arrived_as_close_as_safe,  ///< no way-point left, within near_goal_radius_m of the goal
  no_global_path, safety_stop, no_waypoint, leg_limit,
  interrupted                ///< stop_requested() turned true (the operator's SIGINT, say)
};
const char* outcomeName(LegOutcome outcome);
const char* outcomeName(MissionOutcome outcome);

struct Leg {
  int index = 0;
  Point start_estimate = Point::Zero();
  WaypointChoice choice;
  std::size_t scan_returns = 0, itm_triangles = 0;
  double itm_ms = 0;
  double compute_ms = 0;               ///< the scan in hand to the leg chosen: ITM, registration, merging, planning
  int map_id = -1;                     ///< this leg's map in the mission's MapStore
  LocalMap map;                        ///< a copy (sensor frame + pose), when kept
  PolarScan scan;                      ///< the scan (sensor frame, its pose the estimate), only while on_leg runs and keep_scans
  PoseWithCovariance scan_estimate;    ///< the body's estimate with its covariance when it scanned
  ScanMatch match;                     ///< the scan registered against the previous one (Localization::scans)
  ScanMatch global_match;              ///< ... and against the global map (Localization::scans_global; relative: in the world)
  PoseWithCovariance located;          ///< the body's estimate after the leg's re-localization (= scan_estimate without one)
  std::vector<Point> driven_estimate;  ///< odometry during the leg
  double merge_ms = 0;                 ///< of compute_ms: merging with an earlier map (0 when not merged)
  double back_up_m = 0;                ///< backed straight up this far before following the plan (its spot unfit to turn on)
  double drive_limit_m = 0;            ///< the leg re-scans after driving this far (max_drive_m, or as far as the scan resolved its route)
  LegOutcome status = LegOutcome::timeout;
  std::string outcome;                 ///< "goal reached", "way-point reached", "timeout", "re-scan after N m", or the halt reason
};

struct MissionResult {
  bool arrived = false;                ///< the executive believes it is at the goal
  MissionOutcome status = MissionOutcome::leg_limit;
  std::string outcome;                 ///< in words, with the reason
  planning::PlanResult global_plan;
  std::vector<Leg> legs;
  std::vector<Point> odometry_track;
  double odometry_distance_m = 0;
  Pose final_estimate = Pose::Identity();
  PoseWithCovariance final_estimate_with_covariance;
};

/// The global planner's options: `global`, with the acceptable slope no steeper than the
/// rover's climb limit (a global path the local planner would refuse is no guide).
planning::PlannerOptions globalPlannerOptions(const MissionOptions& options);
/// The local planner's options as the executive uses them: `local`, its footprint widened by
/// drift_margin_m.
planning::PlannerOptions localPlannerOptions(const MissionOptions& options);

/// Runs a mission from `initial` (the rover's known start pose) to `goal` over `global_map`,
/// on odometry. `on_leg` (optional) is called after each leg. The maps go into `maps` when
/// given (an AtlasMapStore on an Atlas file), into an Atlas in memory otherwise.
MissionResult runMission(RoverInterface& rover, const Dem& global_map, const Pose& initial, const Point& goal,
                         const MissionOptions& options = {}, const std::function<void(const Leg&)>& on_leg = {},
                         MapStore* maps = nullptr);

/// The same with the pose taken from `pose` (already started at the rover's pose) and the
/// maps kept in `maps` (which may hold earlier maps: those covering the rover are fall-backs).
MissionResult runMission(RoverInterface& rover, estimation::PoseSource& pose, MapStore& maps, const Dem& global_map,
                         const Point& goal, const MissionOptions& options = {},
                         const std::function<void(const Leg&)>& on_leg = {});

}  // namespace itmnav::navigation
