#include "config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "itmnav/core/errors.h"

namespace itmnav::cli {
namespace {

/// Where a config number may lie: physically plausible, generous, and never a value that would
/// hang or blow up a run (a control step of 0, a negative gain, a billion legs).
struct Range {
  double lo, hi;
  bool open_lo = false, open_hi = false;
  std::string text() const {
    return std::string(open_lo ? "(" : "[") + numberText(lo) + ", " + numberText(hi) + (open_hi ? ")" : "]");
  }
  static std::string numberText(double v) {
    char t[32];
    std::snprintf(t, sizeof t, "%g", v);
    return t;
  }
};
Range closed(double lo, double hi) { return {lo, hi}; }
Range positive(double hi) { return {0, hi, true, false}; }  ///< (0, hi]
Range share() { return {0, 1}; }                            ///< [0, 1]

/// Maps the keys of one YAML section onto struct fields, rejecting unknown keys.
class SectionBinder {
 public:
  SectionBinder(const YAML::Node& node, std::string section, std::string file)
      : node_(node), section_(std::move(section)), file_(std::move(file)) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(section_, "a mapping of key: value");
  }
  template <class T>
  void field(const char* key, T& value) {
    known_.insert(key);
    if (!node_ || node_.IsNull() || !node_[key]) return;
    try {
      value = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      fail(section_ + "." + key, std::is_same_v<T, std::string> ? "a string" : std::is_same_v<T, bool> ? "true or false" : "a number");
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) fail(section_ + "." + key, "a finite number");
    }
  }
  /// The same with the value's range checked here, where the file and key are known.
  template <class T>
  void field(const char* key, T& value, const Range& range) {
    field(key, value);
    const double v = static_cast<double>(value);
    const bool ok = (range.open_lo ? v > range.lo : v >= range.lo) && (range.open_hi ? v < range.hi : v <= range.hi);
    if (!ok) fail(section_ + "." + key, "a value in " + range.text() + ", got " + Range::numberText(v));
  }
  /// A named choice (an enum) read as a string and parsed by `parse`, which throws
  /// InvalidArgument on an unknown name.
  template <class E>
  void choice(const char* key, E& value, E (*parse)(const std::string&)) {
    std::string name;
    field(key, name);
    if (name.empty()) return;
    try {
      value = parse(name);
    } catch (const InvalidArgument& e) {
      fail(section_ + "." + key, e.what());
    }
  }
  bool has(const char* key) const { return node_ && !node_.IsNull() && node_[key]; }
  void finish() const {
    if (!node_ || node_.IsNull()) return;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!known_.count(key)) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        fail(section_ + "." + key, "one of the known keys (" + list + ")");
      }
    }
  }

 public:
  const std::set<std::string>& keys() const { return known_; }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw ConfigError(file_ + ": key '" + key + "': expected " + expected);
  }
  YAML::Node node_;
  std::string section_, file_;
  std::set<std::string> known_;
};

void bind(SectionBinder& b, sim::TerrainOptions& o) {
  b.field("width_m", o.width_m, positive(100000));
  b.field("depth_m", o.depth_m, positive(100000));
  b.field("cell_m", o.cell_m, positive(1));
  b.field("max_fine_vertices", o.max_fine_vertices, closed(1000,1e8));
  b.field("global_dem_cell_m", o.global_dem_cell_m, positive(1000));
  b.field("hill_height_m", o.hill_height_m, closed(-1000,1000));
  b.field("hill_radius_m", o.hill_radius_m, positive(10000));
  b.field("canyon_depth_m", o.canyon_depth_m, closed(-1000,1000));
  b.field("canyon_width_m", o.canyon_width_m, positive(10000));
  b.field("rock_density_scale", o.rock_density_scale, closed(0,100));
  b.field("rock_min_m", o.rock_min_m, positive(100));
  b.field("rock_max_m", o.rock_max_m, positive(100));
  b.field("micro_relief_m", o.micro_relief_m, closed(0,10));
  b.field("dem_detail_m", o.dem_detail_m, closed(0,100));
  b.field("max_area_m2", o.max_area_m2, positive(1e10));
  b.field("max_rocks", o.max_rocks, closed(0,1e8));
  b.finish();
}

void bind(SectionBinder& b, sim::LidarOptions& o) {
  b.field("sensor", o.sensor);
  b.field("azimuth_min_deg", o.azimuth_min_deg, closed(-360,360));
  b.field("azimuth_fov_deg", o.azimuth_fov_deg, positive(360));
  b.field("azimuth_step_deg", o.azimuth_step_deg, positive(360));
  b.field("elevation_min_deg", o.elevation_min_deg, closed(-90,90));
  b.field("elevation_max_deg", o.elevation_max_deg, closed(-90,90));
  b.field("elevation_step_deg", o.elevation_step_deg, positive(180));
  b.field("min_range_m", o.min_range_m, closed(0,100000));
  b.field("max_range_m", o.max_range_m, positive(100000));
  b.field("range_noise_m", o.range_noise_m, closed(0,100));
  b.field("mast_height_m", o.mast_height_m, closed(0,100));
  b.field("seed", o.seed);
  b.finish();
}

void bind(SectionBinder& b, terrain::TriangulationOptions& o) {
  b.field("direction_quantum_rad", o.direction_quantum_rad, closed(0,0.1));
  b.field("method", o.method);
  b.field("returns", o.returns);
  b.finish();
}

void bind(SectionBinder& b, terrain::FilterOptions& o) {
  b.field("min_range_ratio", o.min_range_ratio, share());
  b.field("max_perimeter_m", o.max_perimeter_m, positive(100000));
  b.field("max_incidence_deg", o.max_incidence_deg, closed(0,90));
  b.finish();
}

terrain::DecimationBound decimationBoundFrom(const std::string& name) {
  terrain::DecimationBound bound;
  if (!terrain::parseDecimationBound(name, bound)) throw InvalidArgument("both, line-of-sight or points, got '" + name + "'");
  return bound;
}

void bind(SectionBinder& b, terrain::DecimationOptions& o) {
  b.field("max_error_m", o.max_error_m, positive(10));
  b.field("target_ratio", o.target_ratio, Range{0,1,false,true});
  // Configs written before `bound`: true was today's line-of-sight bound, false points only.
  bool along_line_of_sight = o.bound != terrain::DecimationBound::points;
  b.field("along_line_of_sight", along_line_of_sight);
  if (b.has("along_line_of_sight")) {
    o.bound = along_line_of_sight ? terrain::DecimationBound::line_of_sight : terrain::DecimationBound::points;
  }
  b.choice("bound", o.bound, decimationBoundFrom);
  b.finish();
}

void bind(SectionBinder& b, planning::RoverModel& o) {
  b.field("footprint_radius_m", o.footprint_radius_m, positive(100));
  b.field("width_m", o.width_m, positive(100));
  b.field("length_m", o.length_m, positive(100));
  b.field("theta_min_deg", o.theta_min_deg, closed(-90,90));
  b.field("theta_max_deg", o.theta_max_deg, closed(-90,90));
  b.field("phi_max_deg", o.phi_max_deg, closed(0,90));
  b.field("delta_max_m", o.delta_max_m, positive(100));
  b.field("ka", o.ka, closed(0,1e6));
  b.field("slope_max_deg", o.slope_max_deg, closed(0,90));
  b.field("slope_weight", o.slope_weight, closed(0,1e6));
  b.field("hard_cell_slope_deg", o.hard_cell_slope_deg, closed(0,90));
  b.field("wall_min_area_m2", o.wall_min_area_m2, closed(0,1e6));
  b.field("min_hole_m", o.min_hole_m, closed(0,100));
  b.field("exact_footprint", o.exact_footprint);
  b.finish();
}

YAML::Node loadYaml(const std::string& path, const char* what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw FileError(path, std::string("cannot open ") + what);
  } catch (const YAML::ParserException& e) {
    throw ParseError({path, e.mark.line + 1, std::nullopt}, "yaml", "valid YAML", "a syntax error on this line or the one before");
  }
}

void checkRover(const planning::RoverModel& r, const std::string& file) {
  try {
    planning::validateRover(r);
  } catch (const InvalidArgument& e) {
    throw ConfigError(file + ": " + e.what());
  }
}

void bind(SectionBinder& b, planning::PlannerOptions& o) {  // all but the rover (its own section)
  b.choice("cost", o.cost, &planning::parseCostKind);
  b.choice("area_term", o.area_term, &planning::parseAreaTerm);
  b.choice("algorithm", o.algorithm, &planning::parseSearchAlgorithm);
  b.choice("smoothing", o.smoothing, &planning::parseSmoothing);
  b.field("start_snap_radius_m", o.start_snap_radius_m, closed(0,100));
  b.field("start_snap_max_dz_m", o.start_snap_max_dz_m, closed(0,100));
  b.field("spline_spacing_m", o.spline_spacing_m, positive(100));
  b.field("time_limit_ms", o.time_limit_ms, closed(0,1e9));
  b.finish();
}

void bind(SectionBinder& b, navigation::SegmentationOptions& o) {
  b.field("open_range_m", o.open_range_m, positive(1000));
  b.field("cluttered_range_m", o.cluttered_range_m, positive(1000));
  b.field("min_coverage", o.min_coverage, share());
  b.field("coverage_inner_m", o.coverage_inner_m, closed(0,1000));
  b.field("search_radius_m", o.search_radius_m, positive(100));
  b.field("step_back_m", o.step_back_m, positive(100));
  b.field("min_leg_m", o.min_leg_m, closed(0,1000));
  b.field("level_dz_m", o.level_dz_m, positive(1000));
  b.field("detour_min_distance_m", o.detour_min_distance_m, closed(0,1000));
  b.field("detour_spacing_m", o.detour_spacing_m, positive(100));
  b.field("detour_min_gain", o.detour_min_gain, closed(0,1e6));
  b.field("detour_max_plans", o.detour_max_plans, closed(0,1000));
  b.finish();
}

void bind(SectionBinder& b, navigation::ControllerOptions& o) {
  b.field("k_rho", o.k_rho, positive(100));
  b.field("k_alpha", o.k_alpha, positive(100));
  b.field("k_beta", o.k_beta, Range{-100,0,false,true});
  b.field("max_speed", o.max_speed, positive(10));
  b.field("uphill_boost", o.uphill_boost, closed(1,10));
  b.field("uphill_deg", o.uphill_deg, closed(0,90));
  b.field("max_turn_rate", o.max_turn_rate, positive(20));
  b.field("lookahead_m", o.lookahead_m, positive(100));
  b.field("turn_in_place_deg", o.turn_in_place_deg, closed(0,180));
  b.field("goal_tolerance_m", o.goal_tolerance_m, positive(100));
  b.finish();
}

void bind(SectionBinder& b, estimation::OdometryOptions& o) {  // track_m comes from the rover
  b.field("use_gyro", o.use_gyro);
  b.field("level_at_rest", o.level_at_rest);
  b.field("compass_at_rest", o.compass_at_rest);
  b.field("gyro_bias_at_rest", o.gyro_bias_at_rest);
  b.finish();
}

void bind(SectionBinder& b, estimation::OdometryNoise& o) {
  b.field("sigma_along", o.sigma_along, closed(0,10));
  b.field("sigma_lateral", o.sigma_lateral, closed(0,10));
  b.field("sigma_vertical", o.sigma_vertical, closed(0,10));
  b.field("sigma_tilt", o.sigma_tilt, closed(0,10));
  b.field("sigma_yaw_per_m", o.sigma_yaw_per_m, closed(0,10));
  b.field("sigma_yaw_per_rad", o.sigma_yaw_per_rad, closed(0,10));
  b.field("level_sigma_rad", o.level_sigma_rad, closed(0,10));
  b.field("compass_sigma_rad", o.compass_sigma_rad, closed(0,10));
  b.field("initial_sigma_m", o.initial_sigma_m, closed(0,1000));
  b.field("initial_sigma_rad", o.initial_sigma_rad, closed(0,10));
  b.finish();
}

void bind(SectionBinder& b, navigation::ScanLocalizerOptions& o) {  // all but its ICP options (section icp)
  b.field("voxel_m", o.voxel_m, closed(0, 100));
  b.field("global_voxel_m", o.global_voxel_m, closed(0, 100));
  b.field("min_fitness", o.min_fitness, share());
  b.field("max_disagreement", o.max_disagreement, positive(1e12));
  b.field("fuse_attitude", o.fuse_attitude);
  b.finish();
}

void bind(SectionBinder& b, registration::IcpOptions& o) {
  b.field("max_distance_m", o.max_distance_m, positive(1000));
  b.field("min_gate_m", o.min_gate_m, closed(0, 1000));
  b.field("max_iterations", o.max_iterations, closed(1, 10000));
  b.field("convergence_m", o.convergence_m, positive(1));
  b.field("max_condition", o.max_condition, positive(1e15));
  b.field("covariance_inflation", o.covariance_inflation, positive(1e9));
  b.field("covariance_block_m", o.covariance_block_m, closed(0, 1000));
  b.field("covariance_floor_m", o.covariance_floor_m, closed(0, 1000));
  b.finish();
}

void bind(SectionBinder& b, navigation::MissionOptions& o) {  // the executive's own scalars
  b.field("goal_tolerance_m", o.goal_tolerance_m, positive(1000));
  b.field("goal_approach_tolerance_m", o.goal_approach_tolerance_m, positive(1000));
  b.field("near_goal_radius_m", o.near_goal_radius_m, closed(0,1000));
  b.field("max_legs", o.max_legs, closed(1,100000));
  b.field("control_dt_s", o.control_dt_s, closed(0.001,10));
  b.field("max_leg_time_s", o.max_leg_time_s, positive(86400));
  b.field("rest_s", o.rest_s, closed(0,3600));
  b.field("max_drive_m", o.max_drive_m, positive(1000));
  b.field("min_drive_m", o.min_drive_m, closed(0, 1000));
  b.field("max_resolved_drive_m", o.max_resolved_drive_m, closed(0, 1000));
  b.field("drift_margin_m", o.drift_margin_m, closed(0,100));
  b.field("keep_itms", o.keep_itms);
  b.field("merge_when_snapped_m", o.merge_when_snapped_m, closed(0, 1000));
  b.field("merge_radius_m", o.merge_radius_m, closed(0, 1000));
  b.field("confirm_arrival", o.confirm_arrival);
  b.field("arrival_correction_m", o.arrival_correction_m, closed(0, 1000));
  b.finish();
}

void bind(SectionBinder& b, sim::RoverSimOptions& o) {
  b.field("length_m", o.length_m, positive(100));
  b.field("width_m", o.width_m, positive(100));
  b.field("track_m", o.track_m, positive(100));
  b.field("ground_clearance_m", o.ground_clearance_m, closed(0,100));
  b.field("body_margin_m", o.body_margin_m, closed(0,100));
  b.field("max_speed", o.max_speed, positive(10));
  b.field("max_turn_rate", o.max_turn_rate, positive(20));
  b.field("slip_straight", o.slip_straight, Range{0,1,false,true});
  b.field("slip_per_slope", o.slip_per_slope, closed(0,100));
  b.field("slip_turn", o.slip_turn, Range{0,1,false,true});
  b.field("slip_noise", o.slip_noise, closed(0,1));
  b.field("gyro_bias_rad_s", o.gyro_bias_rad_s, closed(0,1));
  b.field("gyro_noise_rad_s", o.gyro_noise_rad_s, closed(0,1));
  b.field("accel_bias_m_s2", o.accel_bias_m_s2, closed(0,10));
  b.field("accel_noise_m_s2", o.accel_noise_m_s2, closed(0,10));
  b.field("compass_noise_rad", o.compass_noise_rad, closed(0,3.2));
  b.field("encoder_counts_per_m", o.encoder_counts_per_m, positive(1e7));
  b.field("rest_settle_s", o.rest_settle_s, closed(0,3600));
  b.field("tip_roll_deg", o.tip_roll_deg, closed(0,90));
  b.field("tip_pitch_deg", o.tip_pitch_deg, closed(0,90));
  b.field("stuck_after_s", o.stuck_after_s, positive(86400));
  b.field("max_climb_deg", o.max_climb_deg, closed(0,90));
  b.field("noise_free", o.noise_free);
  b.finish();
}

planning::RoverModel roverFromYamlUnchecked(const YAML::Node& root, planning::RoverModel rover, const std::string& path) {
  SectionBinder b(root, "rover", path);
  bind(b, rover);
  checkRover(rover, path);
  return rover;
}

planning::RoverModel loadRoverUnchecked(const std::string& path, planning::RoverModel rover) {
  if (path.empty()) return rover;
  return roverFromYamlUnchecked(loadYaml(path, "rover file"), rover, path);
}

PipelineConfig configFromYamlUnchecked(YAML::Node root, const std::string& path) {  // non-const: a missing section reads as undefined
  PipelineConfig config;
  config.file = path;
  if (root.IsNull()) return config;
  if (!root.IsMap()) throw ConfigError(path + ": expected a mapping of sections (terrain, lidar)");
  static const std::vector<std::string> sections = {"terrain",    "lidar",   "triangulation", "filters",        "decimation",
                                                     "rover",      "planner", "global_planner", "segmentation", "controller",
                                                     "odometry",   "odometry_noise", "mission", "rover_sim",
                                                     "localizer",  "icp"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (std::find(sections.begin(), sections.end(), key) == sections.end()) {
      std::string list;
      for (const auto& k : sections) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(path + ": unknown section '" + key + "': expected one of " + list);
    }
  }
  SectionBinder terrain(root["terrain"], "terrain", path);
  bind(terrain, config.terrain);
  config.lidar = root["lidar"];
  sim::LidarOptions probe;  // reject bad lidar keys now, not at scan time
  SectionBinder lidar(config.lidar, "lidar", path);
  bind(lidar, probe);
  SectionBinder triangulation(root["triangulation"], "triangulation", path);
  bind(triangulation, config.itm.triangulation);
  SectionBinder filters(root["filters"], "filters", path);
  bind(filters, config.itm.filters);
  SectionBinder decimation(root["decimation"], "decimation", path);
  bind(decimation, config.itm.decimation);
  SectionBinder rover(root["rover"], "rover", path);
  bind(rover, config.rover);
  checkRover(config.rover, path);
  SectionBinder planner(root["planner"], "planner", path);
  bind(planner, config.mission.local);
  SectionBinder global_planner(root["global_planner"], "global_planner", path);
  bind(global_planner, config.mission.global);
  SectionBinder segmentation(root["segmentation"], "segmentation", path);
  bind(segmentation, config.mission.segmentation);
  SectionBinder controller(root["controller"], "controller", path);
  bind(controller, config.mission.controller);
  SectionBinder odometry(root["odometry"], "odometry", path);
  bind(odometry, config.mission.odometry);
  SectionBinder odometry_noise(root["odometry_noise"], "odometry_noise", path);
  bind(odometry_noise, config.mission.odometry.noise);
  SectionBinder mission(root["mission"], "mission", path);
  bind(mission, config.mission);
  SectionBinder localizer(root["localizer"], "localizer", path);
  bind(localizer, config.mission.localizer);
  SectionBinder icp(root["icp"], "icp", path);
  bind(icp, config.mission.localizer.icp);
  SectionBinder rover_sim(root["rover_sim"], "rover_sim", path);
  bind(rover_sim, config.rover_sim);
  config.mission.itm = config.itm;
  return config;
}

PipelineConfig loadConfigUnchecked(const std::string& path) {
  if (path.empty()) return PipelineConfig{};
  return configFromYamlUnchecked(loadYaml(path, "configuration file"), path);
}

/// yaml-cpp's own exceptions (a key that is a mapping, say) as a ConfigError naming the file
/// and line, in our words rather than yaml-cpp's.
template <class Load>
auto withYamlErrorsNamed(const std::string& path, Load&& load) {
  try {
    return load();
  } catch (const YAML::Exception& e) {
    const std::string where = e.mark.is_null() ? path : path + ":" + std::to_string(e.mark.line + 1);
    throw ConfigError(where + ": expected a mapping of names (plain words) to values; a key or value here is of another kind");
  }
}

}  // namespace

planning::RoverModel loadRover(const std::string& path, planning::RoverModel rover) {
  return withYamlErrorsNamed(path, [&] { return loadRoverUnchecked(path, rover); });
}

PipelineConfig loadConfig(const std::string& path) {
  return withYamlErrorsNamed(path, [&] { return loadConfigUnchecked(path); });
}

PipelineConfig configFromYaml(const YAML::Node& root, const std::string& where) {
  return withYamlErrorsNamed(where, [&] { return configFromYamlUnchecked(root, where); });
}

planning::RoverModel roverFromYaml(const YAML::Node& root, planning::RoverModel rover, const std::string& where) {
  return withYamlErrorsNamed(where, [&] { return roverFromYamlUnchecked(root, rover, where); });
}

std::vector<std::string> configSectionKeys(const std::string& section) {
  const YAML::Node empty;
  SectionBinder b(empty, section, "");
  PipelineConfig c;
  sim::LidarOptions lidar;
  if (section == "terrain") bind(b, c.terrain);
  else if (section == "lidar") bind(b, lidar);
  else if (section == "triangulation") bind(b, c.itm.triangulation);
  else if (section == "filters") bind(b, c.itm.filters);
  else if (section == "decimation") bind(b, c.itm.decimation);
  else if (section == "rover") bind(b, c.rover);
  else if (section == "planner" || section == "global_planner") bind(b, c.mission.local);
  else if (section == "segmentation") bind(b, c.mission.segmentation);
  else if (section == "controller") bind(b, c.mission.controller);
  else if (section == "odometry") bind(b, c.mission.odometry);
  else if (section == "odometry_noise") bind(b, c.mission.odometry.noise);
  else if (section == "mission") bind(b, c.mission);
  else if (section == "rover_sim") bind(b, c.rover_sim);
  else if (section == "localizer") bind(b, c.mission.localizer);
  else if (section == "icp") bind(b, c.mission.localizer.icp);
  else throw InvalidArgument("unknown configuration section '" + section + "'");
  return {b.keys().begin(), b.keys().end()};
}

sim::LidarOptions lidarOptions(const PipelineConfig& config, const std::string& sensor) {
  return withYamlErrorsNamed(config.file, [&] {
    sim::LidarOptions o = sim::sensorPreset(sensor);
    SectionBinder b(config.lidar, "lidar", config.file);
    bind(b, o);
    o.sensor = sensor;
    return o;
  });
}

experiments::SimMissionOptions simMissionOptions(const PipelineConfig& config, const planning::RoverModel& rover, std::uint64_t seed) {
  experiments::SimMissionOptions o;
  o.mission = config.mission;
  o.mission.local.rover = rover;
  o.mission.global.rover = rover;
  o.lidar = lidarOptions(config, "sick360");
  o.rover = config.rover_sim;
  o.rover.seed = seed;
  return o;
}

experiments::SimMissionOptions simMissionOptions(const PipelineConfig& config, const std::string& rover_file, std::uint64_t seed) {
  return simMissionOptions(config, loadRover(rover_file, config.rover), seed);
}

}  // namespace itmnav::cli
