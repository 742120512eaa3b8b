#include "itmnav/navigation/mission.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "itmnav/core/planar.h"
#include "itmnav/terrain/dem_mesh.h"
#include "itmnav/terrain/itm.h"

namespace itmnav::navigation {
MissionOptions::MissionOptions() {
  global.cost = planning::CostKind::slope;
  global.smoothing = planning::Smoothing::funnel;
  global.start_snap_radius_m = 3.0;
}

planning::PlannerOptions globalPlannerOptions(const MissionOptions& o) {
  planning::PlannerOptions g = o.global;
  g.rover.slope_max_deg = std::min(g.rover.slope_max_deg, std::max(o.local.rover.theta_max_deg, -o.local.rover.theta_min_deg));
  return g;
}

MissionResult runMission(RoverInterface& rover, const Dem& global_map, const Pose& initial, const Point& goal,
                         const MissionOptions& o, const std::function<void(const Leg&)>& on_leg) {
  MissionResult m;
  // Local plans are made in the frame of the leg's scan and driven on odometry, which drifts
  // ~2 % of the way before the next scan: the footprint is widened by that much.
  planning::PlannerOptions local = o.local;
  local.rover.footprint_radius_m += o.drift_margin_m;
  estimation::OdometryOptions odo_options = o.odometry;
  odo_options.track_m = rover.trackWidth();
  estimation::Odometry odometry(initial, rover.read(), odo_options);
  m.odometry_track.push_back(odometry.pose().translation());

  // Global path (§6): the global map as an ITM, the fast distance-and-slope cost.
  const terrain::Itm global_itm = terrain::buildItm(terrain::demToMesh(global_map));
  m.global_plan = planning::plan(global_itm, initial.translation(), goal, globalPlannerOptions(o));
  if (m.global_plan.status != planning::PlanStatus::ok) {
    m.outcome = std::string("no global path: ") + m.global_plan.message;
    return m;
  }
  // The global map's cost-to-goal, for detours when the global path cannot be followed.
  planning::PlanningContext global_context(global_itm, globalPlannerOptions(o));
  const int goal_cell = global_context.locator.locate(goal.x(), goal.y());
  std::vector<double> to_goal;
  if (goal_cell >= 0) to_goal = planning::costToGoal(global_itm, *global_context.cost, goal_cell);
  GlobalKnowledge knowledge;
  knowledge.known = [&](double x, double y) { return std::isfinite(global_map.heightAt(x, y)); };
  knowledge.cost_to_goal = [&](double x, double y) {
    const int c = global_context.locator.locate(x, y);
    return c >= 0 && !to_goal.empty() ? to_goal[c] : std::numeric_limits<double>::infinity();
  };
  std::vector<Point> global_path = m.global_plan.waypoints;
  global_path.back() = Point(goal.x(), goal.y(), global_path.back().z());
  std::size_t progress = 0;
  std::unique_ptr<terrain::Itm> previous_itm;

  for (int leg_index = 0; leg_index < o.max_legs; ++leg_index) {
    if (const auto why = rover.halted()) {
      m.outcome = "safety stop: " + *why;
      break;
    }
    Leg leg;
    leg.index = leg_index;
    rover.rest(o.rest_s);
    odometry.update(rover.read());
    const Pose est = odometry.pose();
    leg.start_estimate = est.translation();
    if (xyDistance(est.translation(), goal) <= o.goal_tolerance_m) {
      m.arrived = true;
      m.outcome = "arrived";
      break;
    }
    // The goal itself was off limits and the last leg reached the nearest safe cell to it.
    if (!m.legs.empty() && m.legs.back().choice.to_goal && m.legs.back().outcome == "goal reached" &&
        xyDistance(est.translation(), m.legs.back().choice.waypoint) <= o.goal_tolerance_m) {
      m.arrived = true;
      m.outcome = "arrived at the nearest safe cell to the goal";
      break;
    }
    // Scan -> ITM, placed with the estimated pose.
    PolarScan scan = rover.scan();
    scan.sensor_pose = est * rover.sensorMount();
    leg.scan_returns = scan.samples.size();
    const auto t0 = std::chrono::steady_clock::now();
    const terrain::ItmPipelineResult built = terrain::buildItmFromScan(scan, o.itm);
    const terrain::Itm itm = terrain::buildItm(terrain::worldFrameMesh(built.decimated));
    leg.itm_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    leg.itm_triangles = itm.cellCount();
    // Way-point and local plan. When this scan offers none (the goal or the way ahead in the
    // blind spot under the mast, say), the previous scan, which saw this spot from afar, may.
    planning::PlanningContext context(itm, local);
    std::size_t progress_before = progress;
    leg.choice = chooseWaypoint(context, global_path, est.translation(), goal, o.segmentation, &progress, knowledge);
    if (!leg.choice.found && previous_itm) {
      planning::PlanningContext earlier(*previous_itm, local);
      std::size_t p = progress_before;
      WaypointChoice again = chooseWaypoint(earlier, global_path, est.translation(), goal, o.segmentation, &p, knowledge);
      if (again.found) {
        again.message = "planned on the previous scan's ITM";
        leg.choice = std::move(again);
        progress = p;
      }
    }
    if (o.keep_itms) leg.itm = itm.mesh;
    if (!leg.choice.found && xyDistance(est.translation(), goal) <= o.segmentation.search_radius_m + o.goal_tolerance_m) {
      m.arrived = true;  // nothing the rover may stand on lies closer to the goal
      m.outcome = "arrived as close as is safe";
      break;
    }
    if (!leg.choice.found) {
      leg.outcome = leg.choice.message;
      m.outcome = "stopped: " + leg.choice.message;
      m.legs.push_back(std::move(leg));
      if (on_leg) on_leg(m.legs.back());
      break;
    }
    // Drive the spline, open loop between scans (odometry only). A start snapped out of the
    // blind spot is driven to first: following the spline from afar cuts the corner towards the
    // look-ahead target, off the cells whose footprints the plan checked (a rover 0.9 m from its
    // snapped start clipped a rock 0.5 m beside the path that way).
    std::vector<Point> route = leg.choice.plan.spline;
    if (!route.empty() && xyDistance(est.translation(), route.front()) > 0.05) {
      const Point from = est.translation(), to = route.front();
      const int steps = static_cast<int>(std::ceil(xyDistance(from, to) / local.spline_spacing_m));
      for (int k = steps - 1; k >= 0; --k) route.insert(route.begin(), from + (to - from) * (double(k) / steps));
    }
    PathFollower follower(route, o.controller);
    leg.outcome = "timeout";
    const double distance_at_start = odometry.distance();
    const double path_length = leg.choice.plan.stats.length_m;
    for (double t = 0; t < o.max_leg_time_s; t += o.control_dt_s) {
      const ControlCommand c = follower.update(odometry.pose());
      if (c.done) {
        leg.outcome = leg.choice.to_goal ? "goal reached" : "way-point reached";
        break;
      }
      const double driven = odometry.distance() - distance_at_start;
      if (o.max_drive_m > 0 && driven >= o.max_drive_m && path_length - driven > 1.0) {
        leg.outcome = "re-scan after " + std::to_string(static_cast<int>(o.max_drive_m)) + " m";
        break;
      }
      rover.drive(c.v, c.omega, o.control_dt_s);
      odometry.update(rover.read());
      leg.driven_estimate.push_back(odometry.pose().translation());
      m.odometry_track.push_back(odometry.pose().translation());
      if (const auto why = rover.halted()) {
        leg.outcome = "safety stop: " + *why;
        break;
      }
    }
    previous_itm = std::make_unique<terrain::Itm>(itm);
    m.legs.push_back(std::move(leg));
    if (on_leg) on_leg(m.legs.back());
    if (rover.halted()) {
      m.outcome = "safety stop: " + *rover.halted();
      break;
    }
  }
  if (m.outcome.empty()) m.outcome = "leg limit reached";
  m.final_estimate = odometry.pose();
  m.odometry_distance_m = odometry.distance();
  return m;
}

}  // namespace itmnav::navigation
