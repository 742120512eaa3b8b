#include "itmnav/experiments/sim_mission.h"

#include <chrono>
#include <algorithm>
#include <cmath>

#include "itmnav/core/geometry.h"
#include "itmnav/report/json.h"
#include "summary.h"

namespace itmnav::experiments {
SimMissionResult runSimulatedMission(const sim::World& world, const spatial::RayCaster& caster, const Point& from, const Point& to,
                                     const SimMissionOptions& o,
                                     const std::function<void(const navigation::Leg&, const Pose&)>& on_leg,
                                     navigation::MapStore* maps) {
  const auto t0 = std::chrono::steady_clock::now();
  const double yaw = std::atan2(to.y() - from.y(), to.x() - from.x());
  sim::SimulatedRover rover(world, caster, o.lidar, from.x(), from.y(), yaw, o.rover);
  // The start pose is known (the operator's fix); odometry takes it from there.
  Pose initial = makePose(rover.truePose().translation(), yaw);
  SimMissionResult r;
  r.mission = navigation::runMission(rover, world.global_dem, initial, to, o.mission,
                                     [&](const navigation::Leg& leg) { if (on_leg) on_leg(leg, rover.truePose()); }, maps);
  r.true_track = rover.trueTrack();
  const Point truth = rover.truePose().translation();
  const double final_error = std::hypot(truth.x() - to.x(), truth.y() - to.y());
  const double travelled = rover.distanceTravelled();
  const Point est = r.mission.final_estimate.translation();
  const double odo_error = (est - truth).head<2>().norm();
  const double allowed = o.reach_tolerance_m + o.reach_drift_fraction * travelled;
  std::vector<double> compute;
  for (const auto& leg : r.mission.legs) compute.push_back(leg.compute_ms);
  const Stats computeMs = stats(compute);
  const double computeMax = compute.empty() ? 0.0 : *std::max_element(compute.begin(), compute.end());
  const bool reached = r.mission.arrived && final_error <= allowed;
  // Heading: the estimate's yaw against the true yaw, wrapped to [0, 180] degrees.
  const double yaw_true = rollPitchYaw(rover.truePose().linear()).z();
  const double yaw_est = rollPitchYaw(r.mission.final_estimate.linear()).z();
  const double heading_error_deg = std::abs(wrapPi(yaw_est - yaw_true)) * 180 / M_PI;
  const Matrix6& cov = r.mission.final_estimate_with_covariance.covariance;
  r.summary = {{"reached", reached},
               {"within_0_5_m", final_error <= 0.5},
               {"within_1_m", final_error <= 1.0},
               {"within_2_m", final_error <= 2.0},
               {"final_heading_error_deg", heading_error_deg},
               {"arrived_by_estimate", r.mission.arrived},
               {"outcome", r.mission.outcome},
               {"outcome_code", navigation::outcomeName(r.mission.status)},
               {"odometry_sigma_xy_m", std::sqrt(std::max(0.0, cov(0, 0) + cov(1, 1)))},
               {"from", {from.x(), from.y()}},
               {"to", {to.x(), to.y()}},
               {"final_error_m", final_error},
               {"reach_allowance_m", allowed},
               {"distance_travelled_m", travelled},
               {"straight_line_m", std::hypot(to.x() - from.x(), to.y() - from.y())},
               {"n_scans", r.mission.legs.size()},
               {"scan_compute_time_ms_median", computeMs.median},
               {"scan_compute_time_ms_max", computeMax},
               {"collisions", rover.collisions()},
               {"tipovers", rover.tipovers()},
               {"odometry_error_m", odo_error},
               {"odometry_error_pct", travelled > 0 ? 100 * odo_error / travelled : 0.0},
               {"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  return r;
}

namespace {
/// A scan match as a leg records it (null when none was tried).
nlohmann::json matchJson(const navigation::ScanMatch& m) {
  if (!m.tried) return nullptr;
  return {{"verdict", m.verdict},
          {"accepted", m.accepted},
          {"fitness", m.icp.fitness},
          {"inlier_rmse_m", m.icp.inlier_rmse_m},
          {"iterations", m.icp.iterations},
          {"degenerate", m.icp.degenerate},
          {"condition_number", std::isfinite(m.icp.condition_number) ? m.icp.condition_number : -1.0},
          {"disagreement", m.disagreement},
          {"ms", m.ms}};
}
}  // namespace

nlohmann::json legJson(const navigation::Leg& leg) {
  const auto& c = leg.choice;
  return {{"index", leg.index},
          {"start_estimate", {leg.start_estimate.x(), leg.start_estimate.y(), leg.start_estimate.z()}},
          {"waypoint", {c.waypoint.x(), c.waypoint.y(), c.waypoint.z()}},
          {"to_goal", c.to_goal},
          {"effective_range_m", c.range_m},
          {"scan_coverage", c.coverage},
          {"step_backs", c.step_backs},
          {"scan_returns", leg.scan_returns},
          {"itm_triangles", leg.itm_triangles},
          {"itm_ms", leg.itm_ms},
          {"compute_time_ms", leg.compute_ms},
          {"plan_status", planning::statusName(c.plan.status)},
          {"plan_time_ms", c.plan.stats.time_ms},
          {"plan_length_m", c.plan.stats.length_m},
          {"plan_nodes_expanded", c.plan.stats.nodes_expanded},
          {"local_path", report::pointsToJson(c.plan.waypoints)},
          {"spline", report::pointsToJson(c.plan.spline)},
          {"plan_map_id", c.map_id},
          {"plan_merged_with_map", c.merged_with},
          {"merge_time_ms", leg.merge_ms},
          {"back_up_m", leg.back_up_m},
          {"drive_limit_m", leg.drive_limit_m},
          {"plan_cells", c.plan.cells},
          {"plan_edge_costs", c.plan.edge_costs},
          {"outcome", leg.outcome},
          {"outcome_code", navigation::outcomeName(leg.status)},
          {"map_id", leg.map_id},
          {"localization", matchJson(leg.match)},
          {"global_localization", matchJson(leg.global_match)},
          {"located_estimate", {leg.located.pose.translation().x(), leg.located.pose.translation().y(), leg.located.pose.translation().z()}}};
}

nlohmann::json missionJson(const SimMissionResult& r) {
  nlohmann::json j = r.summary;
  j["global_path"] = report::pointsToJson(r.mission.global_plan.waypoints);
  j["global_plan"] = {{"status", planning::statusName(r.mission.global_plan.status)},
                      {"length_m", r.mission.global_plan.stats.length_m},
                      {"time_ms", r.mission.global_plan.stats.time_ms}};
  j["legs"] = nlohmann::json::array();
  for (const auto& leg : r.mission.legs) j["legs"].push_back(legJson(leg));
  j["travelled_true"] = report::pointsToJson(r.true_track);
  j["odometry_track"] = report::pointsToJson(r.mission.odometry_track);
  return j;
}

}  // namespace itmnav::experiments
