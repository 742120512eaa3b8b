#include "itmnav/experiments/navigation_experiments.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/core/se3.h"
#include "itmnav/core/geometry.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/planning/corridor.h"
#include "itmnav/terrain/dem_mesh.h"
#include "itmnav/terrain/itm.h"
#include "summary.h"

namespace itmnav::experiments {
namespace {

sim::World makeWorld(std::uint64_t seed, const std::string& dem_file, const sim::TerrainOptions& terrain) {
  return dem_file.empty() ? sim::makeMetWorld(seed, terrain) : sim::makeDemWorld(io::readDem(dem_file), seed, terrain);
}

/// A level-enough spot: terrain under the rover's four corners, no tall rock within `clear`.
bool goodSpot(const sim::World& world, const spatial::RayCaster& caster, double x, double y, double clear) {
  if (clear > 0)
    for (const auto& r : world.rocks)
      if (r.height > 0.05 && std::hypot(r.center.x() - x, r.center.y() - y) < r.radius + clear) return false;
  for (double dx : {-0.6, 0.6})
    for (double dy : {-0.6, 0.6})
      if (!caster.heightAt(x + dx, y + dy)) return false;
  const auto a = caster.heightAt(x - 0.6, y), b = caster.heightAt(x + 0.6, y), c = caster.heightAt(x, y - 0.6), d = caster.heightAt(x, y + 0.6);
  return std::abs(*b - *a) < 1.2 * std::tan(15 * M_PI / 180) && std::abs(*d - *c) < 1.2 * std::tan(15 * M_PI / 180);
}

}  // namespace

nlohmann::json runOdometryExperiment(const OdometryExperimentOptions& o) {
  if (o.runs < 1) throw InvalidArgument("odometry experiment: need at least one run");
  const sim::World world = sim::makeMetWorld(o.seed, o.terrain);
  const spatial::RayCaster caster(world.mesh);
  std::vector<nlohmann::json> runs(o.runs);
  tbb::parallel_for(0, o.runs, [&](int i) {
    sim::Rng rng(sim::hashCombine(o.seed, 0x0D0 + static_cast<std::uint64_t>(i)));
    // A rectangle of varying size somewhere on the terrain, clear of tall rocks at its corners.
    double w = 0, h = 0, x = 0, y = 0;
    for (int tries = 0; tries < 200; ++tries) {
      w = rng.uniform(o.min_side_m, o.max_side_m);
      h = rng.uniform(o.min_side_m, std::min(o.max_side_m, world.depth_m - 4));
      x = rng.uniform(2, world.width_m - 2 - w);
      y = rng.uniform(2, world.depth_m - 2 - h);
      // Drivable all the way round (the loop is blind): no canyon wall or steep flank on it.
      bool ok = true;
      const double perimeter = 2 * (w + h);
      for (double s = 0; s < perimeter && ok; s += 0.5) {
        const double px = s < w ? x + s : s < w + h ? x + w : s < 2 * w + h ? x + w - (s - w - h) : x;
        const double py = s < w ? y : s < w + h ? y + (s - w) : s < 2 * w + h ? y + h : y + h - (s - 2 * w - h);
        ok = goodSpot(world, caster, px, py, 0.35);  // no rock under the wheels: the rover would stall on it
      }
      if (ok) break;
    }
    sim::RoverSimOptions ro = o.rover;
    ro.seed = rng.next();
    ro.ground_clearance_m = 1e9;  // the loop is blind: this measures odometry, not obstacle avoidance
    sim::SimulatedRover rover(world, caster, sim::sensorPreset("sick360"), x, y, 0.0, ro);
    rover.rest(1.0);  // as before every leg of a mission: level, compass, gyro bias
    estimation::OdometryOptions oo = o.odometry;
    oo.track_m = rover.trackWidth();
    estimation::Odometry odo(makePose(rover.truePose().translation(), 0.0), rover.read(), oo);
    const std::vector<Point> corners = {Point(x, y, 0), Point(x + w, y, 0), Point(x + w, y + h, 0), Point(x, y + h, 0), Point(x, y, 0)};
    const std::vector<Point> path = planning::catmullRom(corners, 0.5);
    navigation::PathFollower follower(path, o.controller);
    for (double t = 0; t < 600; t += 0.1) {
      const auto c = follower.update(odo.pose());
      if (c.done || rover.halted()) break;
      rover.drive(c.v, c.omega, 0.1);
      odo.update(rover.read());
    }
    rover.rest(1.0);
    odo.update(rover.read());
    const double err = (odo.pose().translation() - rover.truePose().translation()).head<2>().norm();
    // The covariance's check: the body-frame error and its square normalised by the covariance.
    const PoseWithCovariance estimate = odo.estimate();
    const Tangent6 error = se3Log(estimate.pose.inverse() * rover.truePose());
    std::vector<double> per_axis(6);
    for (int k = 0; k < 6; ++k) per_axis[k] = error[k] * error[k] / estimate.covariance(k, k);
    runs[i] = {{"x", x}, {"y", y}, {"width_m", w}, {"height_m", h}, {"travelled_m", rover.distanceTravelled()}, {"error_m", err},
               {"error_pct", 100 * err / std::max(1e-9, rover.distanceTravelled())}, {"halted", rover.halted().value_or("")},
               {"error_body", std::vector<double>(error.data(), error.data() + 6)},
               {"sigma_body", std::vector<double>{std::sqrt(estimate.covariance(0, 0)), std::sqrt(estimate.covariance(1, 1)),
                                                  std::sqrt(estimate.covariance(2, 2)), std::sqrt(estimate.covariance(3, 3)),
                                                  std::sqrt(estimate.covariance(4, 4)), std::sqrt(estimate.covariance(5, 5))}},
               {"normalised_error_squared", normalisedErrorSquared(estimate, rover.truePose())},
               {"normalised_error_squared_per_axis", per_axis}};
  });
  std::vector<double> pct, dist, nees;
  std::vector<double> axis_mean(6, 0.0);
  for (const auto& r : runs) {
    pct.push_back(r["error_pct"].get<double>());
    dist.push_back(r["travelled_m"].get<double>());
    nees.push_back(r["normalised_error_squared"].get<double>());
    for (int k = 0; k < 6; ++k) axis_mean[k] += r["normalised_error_squared_per_axis"][k].get<double>() / double(runs.size());
  }
  return {{"seed", o.seed}, {"runs", runs}, {"error_pct_mean", stats(pct).mean}, {"error_pct_std", stats(pct).std},
          {"error_pct_median", stats(pct).median}, {"travelled_m_mean", stats(dist).mean},
          {"nees_mean", stats(nees).mean}, {"nees_median", stats(nees).median}, {"nees_dof", 6},
          {"nees_per_axis_mean", axis_mean},
          {"paper", {{"error_pct_mean", 2.19}, {"error_pct_std", 2.25}, {"runs", 29}}}};
}

std::string formatOdometryExperiment(const nlohmann::json& r) {
  char line[640];
  std::snprintf(line, sizeof line,
                "Odometry on %zu closed loops (world seed %llu), mean loop %.1f m: error %.2f %% +- %.2f %% of distance (median %.2f %%); "
                "paper 2.19 %% +- 2.25 %% over 29 runs\n"
                "Covariance check: normalised error squared mean %.2f (median %.2f; 6 when the covariance is right); per axis "
                "(x y z roll pitch yaw, 1 each) %.2f %.2f %.2f %.2f %.2f %.2f\n",
                r["runs"].size(), static_cast<unsigned long long>(r["seed"].get<std::uint64_t>()), r["travelled_m_mean"].get<double>(),
                r["error_pct_mean"].get<double>(), r["error_pct_std"].get<double>(), r["error_pct_median"].get<double>(),
                r["nees_mean"].get<double>(), r["nees_median"].get<double>(), r["nees_per_axis_mean"][0].get<double>(),
                r["nees_per_axis_mean"][1].get<double>(), r["nees_per_axis_mean"][2].get<double>(), r["nees_per_axis_mean"][3].get<double>(),
                r["nees_per_axis_mean"][4].get<double>(), r["nees_per_axis_mean"][5].get<double>());
  return line;
}

namespace {

/// One mission per unit; the world, its ray caster and every start/goal pair are drawn once
/// per process, from the options alone.
class MissionsExperiment final : public SplitExperiment {
 public:
  explicit MissionsExperiment(MissionsExperimentOptions o) : o_(std::move(o)) {
    if (o_.count < 1) throw InvalidArgument("missions experiment: need at least one mission");
  }
  int unitCount() const override { return o_.count; }
  nlohmann::json runUnit(int i) const override;
  nlohmann::json merge(const std::vector<nlohmann::json>& units) const override;
  std::string format(const nlohmann::json& result) const override { return formatMissionsExperiment(result); }
  std::string describeUnit(const nlohmann::json& s) const override {
    char line[512];
    std::snprintf(line, sizeof line, "(%.0f, %.0f) -> (%.0f, %.0f) %s - %s", s["from"][0].get<double>(), s["from"][1].get<double>(),
                  s["to"][0].get<double>(), s["to"][1].get<double>(), s.value("reached", false) ? "reached" : "NOT reached",
                  s.value("outcome", std::string()).c_str());
    return line;
  }

 private:
  struct Setup {
    sim::World world;
    std::unique_ptr<spatial::RayCaster> caster;
    std::vector<std::array<double, 4>> pairs;
  };
  const Setup& setup() const {
    std::call_once(once_, [this] { setup_ = drawPairs(); });
    return *setup_;
  }
  std::unique_ptr<Setup> drawPairs() const;

  MissionsExperimentOptions o_;
  mutable std::once_flag once_;
  mutable std::unique_ptr<Setup> setup_;
};

std::unique_ptr<MissionsExperiment::Setup> MissionsExperiment::drawPairs() const {
  auto s = std::make_unique<Setup>();
  s->world = makeWorld(o_.seed, o_.dem_file, o_.terrain);
  const sim::World& world = s->world;
  s->caster = std::make_unique<spatial::RayCaster>(world.mesh);
  const spatial::RayCaster& caster = *s->caster;
  const double diagonal = std::hypot(world.width_m, world.depth_m);
  if (diagonal < o_.min_distance_m + 4) {
    throw InvalidArgument("missions experiment: the world (" + std::to_string(world.width_m) + " m x " + std::to_string(world.depth_m) +
                          " m) has no pairs " + std::to_string(o_.min_distance_m) + " m apart");
  }
  // Pairs an operator could command: both ends on drivable ground clear of tall rocks, and a
  // route between them on the global map within the rover's slope limit.
  sim::Rng rng(sim::hashCombine(o_.seed, 0x3155));
  const terrain::Itm global_itm = terrain::buildItm(terrain::demToMesh(world.global_dem));
  planning::PlanningContext global_context(global_itm, navigation::globalPlannerOptions(o_.mission.mission));
  for (int draws = 0; static_cast<int>(s->pairs.size()) < o_.count; ++draws) {
    if (draws > 100000) throw InvalidArgument("missions experiment: cannot draw enough start/goal pairs the global map links");
    const double x0 = rng.uniform(2, world.width_m - 2), y0 = rng.uniform(2, world.depth_m - 2);
    const double x1 = rng.uniform(2, world.width_m - 2), y1 = rng.uniform(2, world.depth_m - 2);
    if (std::hypot(x1 - x0, y1 - y0) < o_.min_distance_m) continue;
    if (!goodSpot(world, caster, x0, y0, 0.8) || !goodSpot(world, caster, x1, y1, 0.8)) continue;
    if (planning::plan(global_context, Point(x0, y0, NAN), Point(x1, y1, NAN)).status != planning::PlanStatus::ok) continue;
    s->pairs.push_back({x0, y0, x1, y1});
  }
  return s;
}

nlohmann::json MissionsExperiment::runUnit(int i) const {
  const Setup& setup_now = setup();
  SimMissionOptions mo = o_.mission;
  mo.rover.seed = sim::hashCombine(o_.seed, 100 + static_cast<std::uint64_t>(i));
  mo.mission.keep_itms = false;
  const auto& p = setup_now.pairs.at(static_cast<std::size_t>(i));
  nlohmann::json s;
  try {
    const Point from(p[0], p[1], NAN), to(p[2], p[3], NAN);
    std::unique_ptr<MissionRecorder> recorder;
    if (o_.recorder) {
      mo.mission.keep_itms = true;  // the recorder writes each leg's ITM
      recorder = o_.recorder(i, setup_now.world, *setup_now.caster, from, to, mo);
    }
    std::function<void(const navigation::Leg&, const Pose&)> on_leg;
    if (recorder) on_leg = [&recorder](const navigation::Leg& leg, const Pose& truth) { recorder->leg(leg, truth); };
    const SimMissionResult r = runSimulatedMission(setup_now.world, *setup_now.caster, from, to, mo, on_leg);
    if (recorder) recorder->finish(r);
    s = r.summary;
    s["rover_seed"] = mo.rover.seed;  // itmnav mission --seed reproduces it
  } catch (const Error& e) {
    s = {{"reached", false}, {"outcome", std::string("error: ") + e.what()}, {"from", {p[0], p[1]}}, {"to", {p[2], p[3]}}};
  }
  return s;
}

nlohmann::json MissionsExperiment::merge(const std::vector<nlohmann::json>& results) const {
  int reached = 0, collisions = 0, tipovers = 0, within_0_5 = 0, within_1 = 0, within_2 = 0;
  std::vector<double> err, ratio, wall, odo, heading, compute;
  double scans = 0, metres = 0, compute_max = 0;
  for (const auto& s : results) {
    reached += s.value("reached", false);
    within_0_5 += s.value("within_0_5_m", false);
    within_1 += s.value("within_1_m", false);
    within_2 += s.value("within_2_m", false);
    if (s.contains("final_heading_error_deg")) heading.push_back(s["final_heading_error_deg"].get<double>());
    collisions += s.value("collisions", 0);
    tipovers += s.value("tipovers", 0);
    if (s.contains("final_error_m")) err.push_back(s["final_error_m"].get<double>());
    if (s.contains("distance_travelled_m")) ratio.push_back(s["distance_travelled_m"].get<double>() / s["straight_line_m"].get<double>());
    if (s.contains("wall_time_s")) wall.push_back(s["wall_time_s"].get<double>());
    if (s.contains("odometry_error_pct")) odo.push_back(s["odometry_error_pct"].get<double>());
    if (s.contains("scan_compute_time_ms_median")) {
      compute.push_back(s["scan_compute_time_ms_median"].get<double>());
      compute_max = std::max(compute_max, s["scan_compute_time_ms_max"].get<double>());
    }
    if (s.contains("n_scans") && s.contains("distance_travelled_m")) {
      scans += s["n_scans"].get<double>();
      metres += s["distance_travelled_m"].get<double>();
    }
  }
  const double n = results.empty() ? 1.0 : double(results.size());
  return {{"seed", o_.seed}, {"world", o_.dem_file.empty() ? "met" : o_.dem_file}, {"count", results.size()},
          {"reached", reached}, {"success_rate", reached / n}, {"collisions", collisions}, {"tipovers", tipovers},
          {"within_0_5_m", within_0_5}, {"within_1_m", within_1}, {"within_2_m", within_2},
          {"success_rate_0_5_m", within_0_5 / n}, {"success_rate_1_m", within_1 / n},
          {"success_rate_2_m", within_2 / n},
          {"final_error_m_mean", stats(err).mean}, {"final_error_m_median", stats(err).median}, {"final_error_m_p95", stats(err).p95},
          {"final_error_m_max", err.empty() ? 0.0 : *std::max_element(err.begin(), err.end())},
          {"final_heading_error_deg_mean", stats(heading).mean}, {"final_heading_error_deg_p95", stats(heading).p95},
          {"travelled_over_straight_mean", stats(ratio).mean}, {"odometry_error_pct_mean", stats(odo).mean},
          {"wall_time_s_median", stats(wall).median}, {"wall_time_s_mean", stats(wall).mean},
          {"scan_compute_time_ms_median", stats(compute).median}, {"scan_compute_time_ms_max", compute_max},
          {"metres_per_scan", scans > 0 ? metres / scans : 0.0}, {"missions", results}};
}

}  // namespace

std::unique_ptr<SplitExperiment> missionsExperiment(const MissionsExperimentOptions& options) {
  return std::make_unique<MissionsExperiment>(options);
}

nlohmann::json runMissionsExperiment(const MissionsExperimentOptions& o, const UnitProgress& progress) {
  return runSplitExperiment(*missionsExperiment(o), progress);
}

std::string formatMissionsExperiment(const nlohmann::json& r) {
  std::ostringstream s;
  char line[512];
  std::snprintf(line, sizeof line,
                "%d missions on %s (seed %llu): %d reached (%.0f %%), %d collisions, %d tip-overs; final error mean %.2f m (median %.2f m); "
                "travelled / straight line %.2f; odometry error %.2f %%; wall time per mission median %.1f s\n",
                r["count"].get<int>(), r["world"].get<std::string>().c_str(), static_cast<unsigned long long>(r["seed"].get<std::uint64_t>()),
                r["reached"].get<int>(), 100 * r["success_rate"].get<double>(), r["collisions"].get<int>(), r["tipovers"].get<int>(),
                r["final_error_m_mean"].get<double>(), r["final_error_m_median"].get<double>(), r["travelled_over_straight_mean"].get<double>(),
                r["odometry_error_pct_mean"].get<double>(), r["wall_time_s_median"].get<double>());
  s << line;
  const int n = r["count"].get<int>();
  std::snprintf(line, sizeof line,
                "  true final position within 0.5 m of the goal: %d/%d (%.0f %%); within 1 m: %d/%d (%.0f %%); within 2 m: %d/%d (%.0f %%)\n"
                "  final error: mean %.2f m, median %.2f m, 95th percentile %.2f m, max %.2f m; heading error mean %.2f deg (p95 %.2f deg)\n"
                "  per scan (scan in hand to the leg chosen): median %.0f ms, at most %.0f ms; %.1f m travelled per scan\n",
                r["within_0_5_m"].get<int>(), n, 100 * r["success_rate_0_5_m"].get<double>(), r["within_1_m"].get<int>(), n,
                100 * r["success_rate_1_m"].get<double>(), r["within_2_m"].get<int>(), n, 100 * r["success_rate_2_m"].get<double>(),
                r["final_error_m_mean"].get<double>(), r["final_error_m_median"].get<double>(), r["final_error_m_p95"].get<double>(),
                r["final_error_m_max"].get<double>(), r["final_heading_error_deg_mean"].get<double>(),
                r["final_heading_error_deg_p95"].get<double>(), r.value("scan_compute_time_ms_median", 0.0), r.value("scan_compute_time_ms_max", 0.0),
                r.value("metres_per_scan", 0.0));
  s << line;
  for (const auto& m : r["missions"]) {
    if (m.value("reached", false)) continue;
    std::snprintf(line, sizeof line, "  not reached: (%.1f, %.1f) -> (%.1f, %.1f): %s\n", m["from"][0].get<double>(), m["from"][1].get<double>(),
                  m["to"][0].get<double>(), m["to"][1].get<double>(), m["outcome"].get<std::string>().c_str());
    s << line;
  }
  return s.str();
}

}  // namespace itmnav::experiments
