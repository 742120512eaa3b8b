#include "config.h"

#include <set>

#include "itmnav/core/errors.h"

namespace itmnav::cli {
namespace {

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
      fail(section_ + "." + key, std::is_same_v<T, std::string> ? "a string" : "a number");
    }
  }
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

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const {
    throw ConfigError(file_ + ": key '" + key + "': expected " + expected);
  }
  YAML::Node node_;
  std::string section_, file_;
  std::set<std::string> known_;
};

void bind(SectionBinder& b, sim::TerrainOptions& o) {
  b.field("width_m", o.width_m);
  b.field("depth_m", o.depth_m);
  b.field("cell_m", o.cell_m);
  b.field("max_fine_vertices", o.max_fine_vertices);
  b.field("global_dem_cell_m", o.global_dem_cell_m);
  b.field("hill_height_m", o.hill_height_m);
  b.field("hill_radius_m", o.hill_radius_m);
  b.field("canyon_depth_m", o.canyon_depth_m);
  b.field("canyon_width_m", o.canyon_width_m);
  b.field("rock_density_scale", o.rock_density_scale);
  b.field("rock_min_m", o.rock_min_m);
  b.field("rock_max_m", o.rock_max_m);
  b.field("micro_relief_m", o.micro_relief_m);
  b.field("dem_detail_m", o.dem_detail_m);
  b.finish();
}

void bind(SectionBinder& b, sim::LidarOptions& o) {
  b.field("sensor", o.sensor);
  b.field("azimuth_min_deg", o.azimuth_min_deg);
  b.field("azimuth_fov_deg", o.azimuth_fov_deg);
  b.field("azimuth_step_deg", o.azimuth_step_deg);
  b.field("elevation_min_deg", o.elevation_min_deg);
  b.field("elevation_max_deg", o.elevation_max_deg);
  b.field("elevation_step_deg", o.elevation_step_deg);
  b.field("min_range_m", o.min_range_m);
  b.field("max_range_m", o.max_range_m);
  b.field("range_noise_m", o.range_noise_m);
  b.field("mast_height_m", o.mast_height_m);
  b.field("seed", o.seed);
  b.finish();
}

void bind(SectionBinder& b, terrain::TriangulationOptions& o) {
  b.field("direction_quantum_rad", o.direction_quantum_rad);
  b.field("method", o.method);
  b.finish();
}

void bind(SectionBinder& b, terrain::FilterOptions& o) {
  b.field("min_range_ratio", o.min_range_ratio);
  b.field("max_perimeter_m", o.max_perimeter_m);
  b.field("max_incidence_deg", o.max_incidence_deg);
  b.finish();
}

void bind(SectionBinder& b, terrain::DecimationOptions& o) {
  b.field("max_error_m", o.max_error_m);
  b.field("target_ratio", o.target_ratio);
  b.field("along_line_of_sight", o.along_line_of_sight);
  b.finish();
}

void bind(SectionBinder& b, planning::RoverModel& o) {
  b.field("footprint_radius_m", o.footprint_radius_m);
  b.field("width_m", o.width_m);
  b.field("length_m", o.length_m);
  b.field("theta_min_deg", o.theta_min_deg);
  b.field("theta_max_deg", o.theta_max_deg);
  b.field("phi_max_deg", o.phi_max_deg);
  b.field("delta_max_m", o.delta_max_m);
  b.field("ka", o.ka);
  b.field("slope_max_deg", o.slope_max_deg);
  b.field("slope_weight", o.slope_weight);
  b.field("hard_cell_slope_deg", o.hard_cell_slope_deg);
  b.field("wall_min_area_m2", o.wall_min_area_m2);
  b.field("min_hole_m", o.min_hole_m);
  b.field("exact_footprint", o.exact_footprint);
  b.finish();
}

YAML::Node loadYaml(const std::string& path, const char* what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw FileError(path, std::string("cannot open ") + what);
  } catch (const YAML::ParserException& e) {
    throw ParseError({path, e.mark.line + 1, std::nullopt}, "yaml", "valid YAML", e.msg);
  }
}

void checkRover(const planning::RoverModel& r, const std::string& file) {
  auto need = [&](bool ok, const char* key, const char* expected) {
    if (!ok) throw ConfigError(file + ": key '" + key + "': expected " + expected);
  };
  need(r.footprint_radius_m > 0, "footprint_radius_m", "a positive radius");
  need(r.width_m > 0, "width_m", "a positive width");
  need(r.theta_max_deg > 0 && r.theta_max_deg < 90, "theta_max_deg", "an angle in (0, 90)");
  need(r.theta_min_deg < 0 && r.theta_min_deg > -90, "theta_min_deg", "an angle in (-90, 0)");
  need(r.phi_max_deg > 0 && r.phi_max_deg < 90, "phi_max_deg", "an angle in (0, 90)");
  need(r.delta_max_m > 0, "delta_max_m", "a positive height");
  need(r.ka >= 0, "ka", "a non-negative factor");
  need(r.slope_max_deg > 0 && r.slope_max_deg <= 90, "slope_max_deg", "an angle in (0, 90]");
  need(r.slope_weight >= 0, "slope_weight", "a non-negative factor");
}

}  // namespace

planning::RoverModel loadRover(const std::string& path, planning::RoverModel rover) {
  if (path.empty()) return rover;
  YAML::Node root = loadYaml(path, "rover file");
  SectionBinder b(root, "rover", path);
  bind(b, rover);
  checkRover(rover, path);
  return rover;
}

PipelineConfig loadConfig(const std::string& path) {
  PipelineConfig config;
  if (path.empty()) return config;
  config.file = path;
  YAML::Node root = loadYaml(path, "configuration file");  // non-const: a missing section reads as undefined
  if (root.IsNull()) return config;
  if (!root.IsMap()) throw ConfigError(path + ": expected a mapping of sections (terrain, lidar)");
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    static const std::set<std::string> sections = {"terrain", "lidar", "triangulation", "filters", "decimation", "rover"};
    if (!sections.count(key)) {
      throw ConfigError(path + ": unknown section '" + key + "': expected terrain, lidar, triangulation, filters, decimation or rover");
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
  return config;
}

sim::LidarOptions lidarOptions(const PipelineConfig& config, const std::string& sensor) {
  sim::LidarOptions o = sim::sensorPreset(sensor);
  SectionBinder b(config.lidar, "lidar", config.file);
  bind(b, o);
  o.sensor = sensor;
  return o;
}

}  // namespace itmnav::cli
