#include "itmnav/navigation/mission.h"

#include "itmnav/navigation/attitude_anchor.h"
#include "itmnav/navigation/resolved_drive.h"
#include "itmnav/terrain/scan_merge.h"

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/parallel_invoke.h>

#include "itmnav/core/planar.h"
#include "itmnav/terrain/dem_mesh.h"
#include "itmnav/terrain/itm.h"

namespace itmnav::navigation {
MissionOptions::MissionOptions() {
  global.cost = planning::CostKind::slope;
  global.smoothing = planning::Smoothing::funnel;
  global.start_snap_radius_m = 3.0;
}

const char* outcomeName(LegOutcome o) {
  switch (o) {
    case LegOutcome::goal_reached: return "goal_reached";
    case LegOutcome::waypoint_reached: return "waypoint_reached";
    case LegOutcome::rescan: return "rescan";
    case LegOutcome::timeout: return "timeout";
    case LegOutcome::safety_stop: return "safety_stop";
    case LegOutcome::no_waypoint: return "no_waypoint";
    case LegOutcome::arrival_confirmed: return "arrival_confirmed";
    case LegOutcome::arrival_corrected: return "arrival_corrected";
  }
  return "?";
}

const char* outcomeName(MissionOutcome o) {
  switch (o) {
    case MissionOutcome::arrived: return "arrived";
    case MissionOutcome::arrived_nearest_safe: return "arrived_nearest_safe";
    case MissionOutcome::arrived_as_close_as_safe: return "arrived_as_close_as_safe";
    case MissionOutcome::no_global_path: return "no_global_path";
    case MissionOutcome::safety_stop: return "safety_stop";
    case MissionOutcome::no_waypoint: return "no_waypoint";
    case MissionOutcome::leg_limit: return "leg_limit";
    case MissionOutcome::interrupted: return "interrupted";
  }
  return "?";
}

const char* localizationName(Localization l) {
  return l == Localization::scans_global ? "scans+global" : l == Localization::scans ? "scans" : "odometry";
}

Localization parseLocalization(const std::string& name) {
  if (name == "odometry") return Localization::odometry;
  if (name == "scans") return Localization::scans;
  if (name == "scans+global") return Localization::scans_global;
  throw InvalidArgument("localization: expected odometry, scans or scans+global, got '" + name + "'");
}

planning::PlannerOptions localPlannerOptions(const MissionOptions& o) {
  planning::PlannerOptions l = o.local;
  // Local plans are made in the frame of the leg's scan and driven on odometry, which drifts
  // ~2 % of the way before the next scan: the footprint is widened by that much.
  l.rover.footprint_radius_m += o.drift_margin_m;
  return l;
}

planning::PlannerOptions globalPlannerOptions(const MissionOptions& o) {
  planning::PlannerOptions g = o.global;
  g.rover.slope_max_deg = std::min(g.rover.slope_max_deg, std::max(o.local.rover.theta_max_deg, -o.local.rover.theta_min_deg));
  return g;
}

namespace {

/// The merged patch around the rover reaches this far beyond where its plan joins the first.
constexpr double kPatchMarginM = 1.0;

/// A plan starting further than this from the rover has a snapped start, driven to on its own.
constexpr double kSnappedStartM = 0.05;

/// One mission, step by step: the global path once, then per leg: rest and locate, check for
/// arrival, scan and mesh, choose the way-point, drive.
class MissionRun {
 public:
  MissionRun(RoverInterface& rover, estimation::PoseSource& pose, MapStore& maps, const Dem& global_map, const Point& goal,
             const MissionOptions& o)
      : rover_(rover), pose_(pose), maps_(maps), global_map_(global_map), goal_(goal), o_(o), local_(localPlannerOptions(o)) {}

  MissionResult run(const std::function<void(const Leg&)>& on_leg) {
    m_.odometry_track.push_back(pose_.pose().translation());
    if (planGlobalPath()) {
      for (int leg_index = 0; leg_index < o_.max_legs && !finished_; ++leg_index) runLeg(leg_index, on_leg);
    }
    if (!finished_) finish(MissionOutcome::leg_limit, "leg limit reached");
    m_.final_estimate_with_covariance = pose_.estimate();
    m_.final_estimate = m_.final_estimate_with_covariance.pose;
    m_.odometry_distance_m = pose_.distance();
    return std::move(m_);
  }

 private:
  void finish(MissionOutcome status, std::string message) {
    m_.status = status;
    m_.outcome = std::move(message);
    m_.arrived = status == MissionOutcome::arrived || status == MissionOutcome::arrived_nearest_safe ||
                 status == MissionOutcome::arrived_as_close_as_safe;
    finished_ = true;
  }

  /// §6: the global map as an ITM, the fast distance-and-slope cost; its cost-to-goal guides
  /// detours when the global path cannot be followed.
  bool planGlobalPath() {
    global_itm_ = terrain::buildItm(terrain::demToMesh(global_map_));
    m_.global_plan = planning::plan(global_itm_, pose_.pose().translation(), goal_, globalPlannerOptions(o_));
    if (m_.global_plan.status != planning::PlanStatus::ok) {
      finish(MissionOutcome::no_global_path, std::string("no global path: ") + m_.global_plan.message);
      return false;
    }
    global_context_.emplace(global_itm_, globalPlannerOptions(o_));
    const int goal_cell = global_context_->locator.locate(goal_.x(), goal_.y());
    if (goal_cell >= 0) to_goal_ = planning::costToGoal(global_itm_, *global_context_->cost, goal_cell);
    knowledge_.known = [this](double x, double y) { return std::isfinite(global_map_.heightAt(x, y)); };
    knowledge_.cost_to_goal = [this](double x, double y) {
      const int c = global_context_->locator.locate(x, y);
      return c >= 0 && !to_goal_.empty() ? to_goal_[c] : std::numeric_limits<double>::infinity();
    };
    global_path_ = m_.global_plan.waypoints;
    global_path_.back() = Point(goal_.x(), goal_.y(), global_path_.back().z());
    return true;
  }

  void runLeg(int leg_index, const std::function<void(const Leg&)>& on_leg) {
    if (o_.stop_requested && o_.stop_requested()) {
      return finish(MissionOutcome::interrupted, "interrupted after " + std::to_string(leg_index) + " legs");
    }
    if (const auto why = rover_.halted()) return finish(MissionOutcome::safety_stop, "safety stop: " + *why);
    Leg leg;
    leg.index = leg_index;
    leg.drive_limit_m = o_.max_drive_m;
    rover_.rest(o_.rest_s);
    pose_.update(rover_.read());
    Pose est = pose_.pose();
    leg.start_estimate = est.translation();
    // With scan matching the arrival is checked after the scan, on the corrected estimate
    // (the last leg's drift corrected): one scan more per mission.
    const bool confirm = o_.confirm_arrival && o_.localization != Localization::odometry;
    if (!confirm) {
      if (const auto arrived = arrival(est)) return finish(arrived->status, arrived->message);
    }
    const auto compute_start = std::chrono::steady_clock::now();
    scanAndMesh(leg, est);
    est = pose_.pose();  // re-localized by the scan, or as it was
    if (const auto arrived = confirm ? arrival(est) : std::nullopt) {
      leg.status = LegOutcome::arrival_confirmed;
      leg.outcome = "arrival confirmed by a scan";
      leg.compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - compute_start).count();
      if (o_.arrival_correction_m > 0 && xyDistance(est.translation(), arrived->target) > o_.arrival_correction_m) {
        correctArrival(leg, est, arrived->target);
      }
      if (const auto why = rover_.halted()) finish(MissionOutcome::safety_stop, "safety stop: " + *why);
      else finish(arrived->status, arrived->message);
      return record(std::move(leg), on_leg);
    }
    chooseLeg(leg, est);
    leg.compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - compute_start).count();
    if (!leg.choice.found && xyDistance(est.translation(), goal_) <= o_.near_goal_radius_m) {
      return finish(MissionOutcome::arrived_as_close_as_safe, "arrived as close as is safe");  // nothing the rover may stand on lies closer
    }
    if (!leg.choice.found) {
      leg.status = LegOutcome::no_waypoint;
      leg.outcome = leg.choice.message;
      finish(MissionOutcome::no_waypoint, "stopped: " + leg.choice.message);
      return record(std::move(leg), on_leg);
    }
    const double driven_before = pose_.distance();
    drive(leg, est);
    last_drive_m_ = pose_.distance() - driven_before;
    record(std::move(leg), on_leg);
    if (const auto why = rover_.halted()) finish(MissionOutcome::safety_stop, "safety stop: " + *why);
  }

  void record(Leg leg, const std::function<void(const Leg&)>& on_leg) {
    m_.legs.push_back(std::move(leg));
    if (on_leg) on_leg(m_.legs.back());
    m_.legs.back().scan = PolarScan{};  // seen by on_leg; not kept for the whole mission
  }

  /// Where the mission ends and how, once the estimate says the rover is there.
  struct Arrival {
    MissionOutcome status;
    std::string message;
    Point target;  ///< the goal, or the nearest safe cell to it that the last leg reached
  };

  std::optional<Arrival> arrival(const Pose& est) const {
    if (xyDistance(est.translation(), goal_) <= o_.goal_tolerance_m) return Arrival{MissionOutcome::arrived, "arrived", goal_};
    // The goal itself was off limits and the last leg reached the nearest safe cell to it.
    if (!m_.legs.empty() && m_.legs.back().choice.to_goal && m_.legs.back().status == LegOutcome::goal_reached &&
        xyDistance(est.translation(), m_.legs.back().choice.waypoint) <= o_.goal_tolerance_m) {
      return Arrival{MissionOutcome::arrived_nearest_safe, "arrived at the nearest safe cell to the goal", m_.legs.back().choice.waypoint};
    }
    return std::nullopt;
  }

  /// The rest of the way to `target` on the confirming scan's corrected estimate, straight (the
  /// last leg's plan ended there, and the rover stands within goal_tolerance_m of it).
  void correctArrival(Leg& leg, const Pose& est, const Point& target) {
    leg_steps_ = 0;
    const Point from = est.translation();
    const int steps = std::max(1, static_cast<int>(std::ceil(xyDistance(from, target) / local_.spline_spacing_m)));
    std::vector<Point> segment;
    for (int k = 0; k <= steps; ++k) segment.push_back(from + (target - from) * (double(k) / steps));
    ControllerOptions controller = o_.controller;
    controller.goal_tolerance_m = std::min(controller.goal_tolerance_m, o_.goal_approach_tolerance_m);
    const double distance_at_start = pose_.distance();
    const std::string confirmed = leg.outcome;
    const std::string cm = std::to_string(std::lround(100 * xyDistance(from, target))) + " cm";
    if (follow(leg, segment, controller, distance_at_start, false)) {
      leg.status = LegOutcome::arrival_corrected;
      leg.outcome = confirmed + ", then " + cm + " on its corrected estimate";
    } else if (!rover_.halted()) {  // timed out: still arrived by the scan (a halt is a safety stop)
      leg.status = LegOutcome::arrival_confirmed;
      leg.outcome = confirmed + "; the last " + cm + " not driven (" + leg.outcome + ")";
    }
    last_drive_m_ = pose_.distance() - distance_at_start;
  }

  /// Scan -> ITM, kept in the sensor frame and placed with the estimated pose.
  void scanAndMesh(Leg& leg, const Pose& est) {
    PolarScan scan = rover_.scan();
    scan.sensor_pose = est * rover_.sensorMount();
    elevation_step_ = resolvedDrives() ? scanElevationStep(scan) : 0;
    leg.scan_returns = scan.samples.size();
    leg.scan_estimate = pose_.estimate();
    leg.located = leg.scan_estimate;
    if (o_.keep_scans) leg.scan = scan;
    const auto t0 = std::chrono::steady_clock::now();
    const PoseWithCovariance sensor_estimate = compose(leg.scan_estimate, {rover_.sensorMount(), Matrix6::Zero()});
    if (scan.samples.size() < 3) {  // nothing to mesh (a blind sensor, a fault): an empty map
      leg.map_id = maps_.add(TriangleMesh{}, sensor_estimate, &scan);
      leg.itm_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      return;
    }
    // The ITM and the registration against the previous scan need only the scan: side by side
    // (each is parallel inside, neither on both cores all the time). Neither depends on the
    // threads, so the leg does not either.
    const bool matching = o_.localization != Localization::odometry;
    terrain::ItmPipelineResult built;
    double built_ms = 0;
    tbb::parallel_invoke(
        [&] {
          built = terrain::buildItmFromScan(scan, o_.itm);
          built_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        },
        [&] {
          if (matching) match(leg, scan, sensor_estimate);  // its own time: leg.match.ms
        });
    const auto t1 = std::chrono::steady_clock::now();
    leg.map_id = maps_.add(std::move(built.decimated.mesh), {built.decimated.sensor_pose, sensor_estimate.covariance}, &scan);
    leg.itm_triangles = maps_.worldItm(leg.map_id).cellCount();
    leg.itm_ms = built_ms + std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    if (matching) relocalize(leg, sensor_estimate);
    leg.located = pose_.estimate();
    if (o_.keep_itms) leg.map = maps_.map(leg.map_id);
  }

  /// The scan registered against the previous one (leg.match); its points are kept for the
  /// global match.
  void match(Leg& leg, const PolarScan& scan, const PoseWithCovariance& sensor_estimate) {
    scan_points_.clear();
    scan_points_.reserve(scan.samples.size());
    for (const auto& sample : scan.samples) scan_points_.push_back(polarToCartesian(sample));
    leg.match = localizer_.match(scan_points_, sensor_estimate);
  }

  /// An accepted match becomes an `icp` relation in the map store, and the pose the store
  /// derives through it corrects the pose source.
  void relocalize(Leg& leg, const PoseWithCovariance& sensor_estimate) {
    const std::vector<Point>& points = scan_points_;
    const int previous = previous_scan_map_;
    previous_scan_map_ = leg.map_id;
    // The attitude read at rest (levelled, compass), independent at every scan.
    const Eigen::Matrix3d attitude = sensor_estimate.pose.linear(), attitude_cov = sensor_estimate.covariance.bottomRightCorner<3, 3>();
    if (leg.match.accepted && previous >= 0) {
      maps_.relate(previous, leg.map_id, leg.match.relative, "icp");
      if (o_.localizer.fuse_attitude) {
        anchor_.extendRun(leg.map_id, attitude, attitude_cov);
        anchor_.anchor(maps_);
      }
      correctFromStore(leg.map_id);
    } else {
      anchor_.startRun(leg.map_id, attitude, attitude_cov);
    }
    if (o_.localization != Localization::scans_global) return;
    // Then against the global map, from the estimate as corrected so far: an accepted match
    // places the map in the site directly, and the chain through it wins where it is the
    // less uncertain one.
    if (!localizer_.hasGlobalMap()) localizer_.setGlobalMap(global_itm_.mesh);
    leg.global_match = localizer_.matchGlobal(points, maps_.estimate(leg.map_id));
    if (!leg.global_match.accepted) return;
    maps_.placeInSite(leg.map_id, leg.global_match.relative, "icp-global");
    correctFromStore(leg.map_id);
  }

  /// The pose source, the store and the localizer follow the pose the store derives now.
  void correctFromStore(int map_id) {
    const PoseWithCovariance sensor = maps_.estimate(map_id);
    pose_.correct(compose(sensor, {rover_.sensorMount().inverse(), Matrix6::Zero()}));
    maps_.correctedTo(sensor);
    localizer_.corrected(sensor);
  }

  /// The way-point and the local plan. When this scan offers none (the goal or the way ahead
  /// in the blind spot under the mast, say), the newest earlier map covering the rover, which
  /// saw this spot from afar, may.
  void chooseLeg(Leg& leg, const Pose& est) {
    const std::size_t progress_before = progress_;
    if (maps_.map(leg.map_id).mesh.triangles.empty()) {
      leg.choice.message = "the scan has no returns to mesh";
    } else {
      // The patch around the rover that replanOnPatch plans on when the start is snapped (on
      // the sick360, nearly every leg: the blind spot under the mast) is merged while the
      // way-point is chosen, and dropped if it is not needed.
      const terrain::Itm& itm = maps_.worldItm(leg.map_id);
      const int earlier = patchMergeNeeded() ? earlierMapCovering(leg.map_id, est.translation()) : -1;
      const LocalMap* now = &maps_.map(leg.map_id);
      const LocalMap* before = earlier >= 0 ? &maps_.map(earlier) : nullptr;
      std::optional<terrain::MergeResult> patch;
      std::optional<planning::PlanningContext> context;
      tbb::parallel_invoke(
          [&] {
            context.emplace(itm, local_);
            leg.choice = chooseWaypoint(*context, global_path_, est.translation(), goal_, o_.segmentation, &progress_, knowledge_);
          },
          [&] {
            if (before) patch = mergePatch(*now, *before, est.translation());
          });
      leg.choice.map_id = leg.map_id;
      if (leg.choice.found) {
        replanOnMerged(leg, est, progress_before, patch ? &*patch : nullptr);
        if (leg.choice.map_id == leg.map_id) leg.drive_limit_m = driveLimit(leg, est, *context);
        return;
      }
    }
    for (int id : maps_.mapsCovering(est.translation().x(), est.translation().y(), local_.start_snap_radius_m)) {
      if (id == leg.map_id) continue;
      planning::PlanningContext earlier(maps_.worldItm(id), local_);
      std::size_t p = progress_before;
      WaypointChoice again = chooseWaypoint(earlier, global_path_, est.translation(), goal_, o_.segmentation, &p, knowledge_);
      if (again.found) {
        again.message = "planned on an earlier scan's ITM (map " + std::to_string(id) + ")";
        again.map_id = id;
        leg.choice = std::move(again);
        progress_ = p;
      }
      break;  // the newest earlier map only: older ones saw this place from further away
    }
  }

  /// Whether a snapped start is planned again on a merged patch (replanOnMerged).
  bool patchMergeNeeded() const {
    return o_.localization != Localization::odometry && o_.merge_when_snapped_m > 0 && o_.merge_radius_m > 0;
  }

  /// The newest map other than `map_id` covering `at`, or -1.
  int earlierMapCovering(int map_id, const Point& at) {
    for (int id : maps_.mapsCovering(at.x(), at.y()))
      if (id != map_id) return id;
    return -1;
  }

  /// Both maps cropped to merge_radius_m around `rover` and merged (not decimated: the patch
  /// serves one leg only). Touches neither the store nor the executive: safe beside the
  /// way-point's choice.
  terrain::MergeResult mergePatch(const LocalMap& now, const LocalMap& before, const Point& rover) const {
    terrain::MergeOptions mo;
    mo.decimate = false;
    return terrain::mergeScans({terrain::cropSource({now.mesh, now.pose}, rover, o_.merge_radius_m),
                                terrain::cropSource({before.mesh, before.pose}, rover, o_.merge_radius_m)},
                               mo);
  }

  /// A start snapped out of the blind spot under the mast is driven to blind. The newest
  /// earlier map covering the rover saw that spot from afar: this scan's ITM merged with it
  /// holds both, and a plan on it that starts nearer the rover replaces the first. All of both
  /// maps are merged, or with merge_radius_m only a patch around the rover (replanOnPatch).
  void replanOnMerged(Leg& leg, const Pose& est, std::size_t progress_before, const terrain::MergeResult* patch) {
    const Point rover = est.translation();
    const double snapped = xyDistance(rover, leg.choice.plan.start);
    // Maps placed by odometry alone disagree by centimetres where they meet: merged only once registered.
    if (o_.localization == Localization::odometry || o_.merge_when_snapped_m <= 0 || snapped < o_.merge_when_snapped_m) return;
    const int earlier = earlierMapCovering(leg.map_id, rover);
    if (earlier < 0) return;
    if (o_.merge_radius_m > 0) {
      if (patch) replanOnPatch(leg, est, earlier, snapped, *patch);
      return;
    }
    const LocalMap &now = maps_.map(leg.map_id), &before = maps_.map(earlier);
    terrain::MergeOptions mo;
    mo.decimation = o_.itm.decimation;
    const terrain::MergeResult merged = terrain::mergeScans({{now.mesh, now.pose}, {before.mesh, before.pose}}, mo);
    leg.merge_ms = merged.stats.time_ms;
    const terrain::Itm itm = terrain::buildItm(terrain::worldFrameMesh(merged.merged));
    planning::PlanningContext context(itm, local_);
    const std::string merged_message =
        "planned on this scan's ITM merged with map " + std::to_string(earlier) + " (the rover's spot is in the scan's blind spot)";
    // The way-point chosen again on the merged ITM from `from`; true when it replaced the leg's.
    auto chooseFrom = [&](const Point& from, double worse_than) {
      std::size_t p = progress_before;
      WaypointChoice again = chooseWaypoint(context, global_path_, from, goal_, o_.segmentation, &p, knowledge_);
      if (!again.found || xyDistance(from, again.plan.start) >= worse_than) return false;
      again.map_id = leg.map_id;
      again.merged_with = earlier;
      again.message = merged_message;
      leg.choice = std::move(again);
      progress_ = p;
      return true;
    };
    if (!chooseFrom(rover, snapped)) return;
    if (xyDistance(rover, leg.choice.plan.start) >= o_.merge_when_snapped_m) backAwayFirst(leg, est, [&](const Point& from) { return chooseFrom(from, 0.1); });
  }

  /// merge_radius_m > 0: both maps cropped to it around the rover and merged (not decimated: the
  /// patch serves this leg only); a plan on the patch from the rover to where the first plan
  /// leaves it, spliced onto the rest of the first plan, replaces that when it starts nearer.
  void replanOnPatch(Leg& leg, const Pose& est, int earlier, double snapped, const terrain::MergeResult& merged) {
    const Point rover = est.translation();
    leg.merge_ms = merged.stats.time_ms;
    if (merged.merged.triangleCount() == 0) return;
    const terrain::Itm itm = terrain::buildItm(terrain::worldFrameMesh(merged.merged));
    planning::PlanningContext context(itm, local_);
    const planning::PlanResult first = leg.choice.plan;
    auto bridgeFrom = [&](const Point& from, double worse_than) {
      std::optional<planning::PlanResult> again = bridged(context, from, first);
      if (!again || xyDistance(from, again->start) >= worse_than) return false;
      leg.choice.plan = std::move(*again);
      return true;
    };
    if (!bridgeFrom(rover, snapped)) return;
    leg.choice.merged_with = earlier;
    leg.choice.message = "planned from the rover on this scan's ITM merged with map " + std::to_string(earlier) +
                         " near it (the rover's spot is in the scan's blind spot)";
    if (xyDistance(rover, leg.choice.plan.start) >= o_.merge_when_snapped_m) backAwayFirst(leg, est, [&](const Point& from) { return bridgeFrom(from, 0.1); });
  }

  /// `first` (a plan on this scan's ITM) from where it leaves the merged patch on, preceded by
  /// a plan on the patch from `from` to that point (1 m inside the patch's edge); `first`'s
  /// way-point itself when the patch holds all of it. The cells are `first`'s (on the scan's ITM).
  std::optional<planning::PlanResult> bridged(planning::PlanningContext& patch, const Point& from, const planning::PlanResult& first) {
    const std::vector<Point>& route = first.spline;
    if (route.empty()) return std::nullopt;
    const double junction_m = o_.merge_radius_m - kPatchMarginM;
    std::size_t j = 0;
    while (j + 1 < route.size() && xyDistance(from, route[j]) < junction_m) ++j;
    planning::PlanResult bridge = planning::plan(patch, from, route[j]);
    if (bridge.status != planning::PlanStatus::ok || bridge.spline.empty()) return std::nullopt;
    planning::PlanResult out = first;
    out.start = bridge.start;
    out.start_requested = bridge.start_requested;
    out.spline = bridge.spline;
    out.spline.insert(out.spline.end(), route.begin() + static_cast<std::ptrdiff_t>(j) + 1, route.end());
    out.waypoints = bridge.waypoints;
    for (const Point& w : first.waypoints)
      if (xyDistance(from, w) >= junction_m) out.waypoints.push_back(w);
    out.stats.length_m = 0;
    for (std::size_t k = 1; k < out.spline.size(); ++k) out.stats.length_m += (out.spline[k] - out.spline[k - 1]).norm();
    out.stats.time_ms = first.stats.time_ms + bridge.stats.time_ms;
    out.stats.nodes_expanded = first.stats.nodes_expanded + bridge.stats.nodes_expanded;
    return out;
  }

  /// Even with the earlier map the rover's spot is unfit to stand on: it stopped beside an
  /// obstacle, and turning on the spot towards the plan could sweep it. Backing straight up
  /// the way it came (just driven, so clear) to where `replanFrom` (true when it replaced the
  /// leg's plan) finds a plan starting under the rover avoids that.
  template <class ReplanFrom>
  void backAwayFirst(Leg& leg, const Pose& est, ReplanFrom&& replanFrom) {
    for (double back : {0.5, 1.0}) {
      if (back > last_drive_m_ + 1e-9) break;
      const std::string message = leg.choice.message;
      if (!replanFrom((est * Eigen::Translation3d(-back, 0, 0)).translation())) continue;
      leg.choice.message = message + "; backed up " + (back < 0.75 ? "0.5" : "1") + " m first (the rover's spot is unfit to turn on)";
      leg.back_up_m = back;
      return;
    }
  }

  /// Whether legs drive as far as their scans resolved them (MissionOptions::max_resolved_drive_m).
  bool resolvedDrives() const { return o_.max_resolved_drive_m > o_.min_drive_m; }

  /// How far the leg drives before re-scanning: as far as the scan resolved its route, within
  /// [min_drive_m, max_resolved_drive_m] (resolved_drive.h), else max_drive_m. The route starts
  /// after backing up and the straight drive to a snapped start (see drive).
  double driveLimit(const Leg& leg, const Pose& est, planning::PlanningContext& context) const {
    const std::vector<Point>& route = leg.choice.plan.spline;
    if (!resolvedDrives() || route.empty()) return o_.max_drive_m;
    const Point from = (est * Eigen::Translation3d(-leg.back_up_m, 0, 0)).translation();
    const double approach = xyDistance(from, route.front()) > kSnappedStartM ? xyDistance(from, route.front()) : 0;
    const Point sensor = maps_.map(leg.map_id).pose.translation();
    return resolvedDriveLimit(route, leg.back_up_m + approach, sensor, elevation_step_, context, o_.min_drive_m, o_.max_resolved_drive_m)
        .value_or(o_.max_drive_m);
  }

  /// Drives the spline, open loop between scans (odometry only). A start snapped out of the
  /// blind spot is driven to first, straight and on its own: following the spline from afar cuts
  /// the corner towards the look-ahead target, off the cells whose footprints the plan checked (a
  /// rover 0.9 m from its snapped start clipped a rock 0.5 m beside the path that way), and so
  /// did a segment to the start put before the spline as one route (the look-ahead reaches past
  /// the start onto the spline: the rover arced into a 22 cm rock, MET seed 4).
  void drive(Leg& leg, Pose est) {
    const double distance_at_start = pose_.distance();
    leg_steps_ = 0;  // max_leg_time_s holds for the whole leg: backing up, the snapped start and the spline
    if (leg.back_up_m > 0) {
      const double speed = 0.5 * o_.controller.max_speed;
      leg.status = LegOutcome::timeout;
      leg.outcome = "timeout";
      while (pose_.distance() - distance_at_start < leg.back_up_m)
        if (legTimeUp() || !step(leg, -speed, 0)) return;
      est = pose_.pose();
    }
    const std::vector<Point>& route = leg.choice.plan.spline;
    if (!route.empty() && xyDistance(est.translation(), route.front()) > kSnappedStartM) {
      const Point from = est.translation(), to = route.front();
      const int steps = static_cast<int>(std::ceil(xyDistance(from, to) / local_.spline_spacing_m));
      std::vector<Point> segment;
      for (int k = 0; k <= steps; ++k) segment.push_back(from + (to - from) * (double(k) / steps));
      ControllerOptions approach = o_.controller;
      approach.goal_tolerance_m = std::min(approach.goal_tolerance_m, kSnappedStartM);
      if (!follow(leg, segment, approach, distance_at_start, false)) return;
    }
    ControllerOptions controller = o_.controller;
    if (leg.choice.to_goal) controller.goal_tolerance_m = std::min(controller.goal_tolerance_m, o_.goal_approach_tolerance_m);
    follow(leg, route, controller, distance_at_start, true);
  }

  /// Follows `route` until its end (true), a re-scan stop, a timeout or a halt (false); sets the
  /// leg's outcome. `ends_leg`: reaching the end is the leg's way-point (or goal) reached.
  bool follow(Leg& leg, const std::vector<Point>& route, const ControllerOptions& controller, double distance_at_start, bool ends_leg) {
    PathFollower follower(route, controller);
    leg.status = LegOutcome::timeout;
    leg.outcome = "timeout";
    const double path_length = leg.choice.plan.stats.length_m;
    while (!legTimeUp()) {
      const ControlCommand c = follower.update(pose_.pose());
      if (c.done) {
        if (ends_leg) {
          leg.status = leg.choice.to_goal ? LegOutcome::goal_reached : LegOutcome::waypoint_reached;
          leg.outcome = leg.choice.to_goal ? "goal reached" : "way-point reached";
        }
        return true;
      }
      const double driven = pose_.distance() - distance_at_start;
      const double limit = leg.drive_limit_m;
      if (limit > 0 && driven >= limit && path_length - driven > kDriveOnWithinM) {
        leg.status = LegOutcome::rescan;
        leg.outcome = "re-scan after " + std::to_string(static_cast<int>(limit)) + " m";
        return false;
      }
      if (!step(leg, c.v, c.omega)) return false;
    }
    return false;
  }

  /// One control step of the drive, odometry updated and recorded; false when the rover halted.
  bool step(Leg& leg, double v, double omega) {
    rover_.drive(v, omega, o_.control_dt_s);
    ++leg_steps_;
    pose_.update(rover_.read());
    leg.driven_estimate.push_back(pose_.pose().translation());
    m_.odometry_track.push_back(pose_.pose().translation());
    if (const auto why = rover_.halted()) {
      leg.status = LegOutcome::safety_stop;
      leg.outcome = "safety stop: " + *why;
      return false;
    }
    return true;
  }

  /// The leg's control steps so far; it has max_leg_time_s / control_dt_s of them (rounded).
  bool legTimeUp() const { return leg_steps_ >= std::lround(o_.max_leg_time_s / o_.control_dt_s); }
  long leg_steps_ = 0;
  RoverInterface& rover_;
  estimation::PoseSource& pose_;
  MapStore& maps_;
  const Dem& global_map_;
  const Point goal_;
  const MissionOptions& o_;
  planning::PlannerOptions local_;
  terrain::Itm global_itm_;
  std::optional<planning::PlanningContext> global_context_;
  std::vector<double> to_goal_;
  GlobalKnowledge knowledge_;
  std::vector<Point> global_path_;
  std::size_t progress_ = 0;
  MissionResult m_;
  bool finished_ = false;
  ScanLocalizer localizer_{o_.localizer};
  AttitudeAnchor anchor_;
  std::vector<Point> scan_points_;  ///< the leg's scan in its sensor frame (scan matching)
  double elevation_step_ = 0;  ///< the leg's scan's (resolved_drive.h; 0 when not needed)
  double last_drive_m_ = 0;  ///< how far the last leg drove (the way back is known clear that far)  ///< the run of maps linked by accepted matches, and their attitudes read at rest
  int previous_scan_map_ = -1;  ///< the map of the scan the localizer holds as its target
};

}  // namespace

MissionResult runMission(RoverInterface& rover, estimation::PoseSource& pose, MapStore& maps, const Dem& global_map,
                         const Point& goal, const MissionOptions& options, const std::function<void(const Leg&)>& on_leg) {
  return MissionRun(rover, pose, maps, global_map, goal, options).run(on_leg);
}

MissionResult runMission(RoverInterface& rover, const Dem& global_map, const Pose& initial, const Point& goal,
                         const MissionOptions& options, const std::function<void(const Leg&)>& on_leg, MapStore* maps) {
  estimation::OdometryOptions odo_options = options.odometry;
  odo_options.track_m = rover.trackWidth();
  estimation::Odometry odometry(initial, rover.read(), odo_options);
  if (maps) return runMission(rover, odometry, *maps, global_map, goal, options, on_leg);
  atlas::Atlas atlas = atlas::Atlas::inMemory();
  AtlasMapStore in_memory(atlas, {});
  return runMission(rover, odometry, in_memory, global_map, goal, options, on_leg);
}

}  // namespace itmnav::navigation
