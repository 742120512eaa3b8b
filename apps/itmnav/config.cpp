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

}  // namespace

PipelineConfig loadConfig(const std::string& path) {
  PipelineConfig config;
  if (path.empty()) return config;
  config.file = path;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw FileError(path, "cannot open configuration file");
  } catch (const YAML::ParserException& e) {
    throw ParseError({path, e.mark.line + 1, std::nullopt}, "yaml", "valid YAML", e.msg);
  }
  if (root.IsNull()) return config;
  if (!root.IsMap()) throw ConfigError(path + ": expected a mapping of sections (terrain, lidar)");
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    static const std::set<std::string> sections = {"terrain", "lidar", "triangulation", "filters", "decimation"};
    if (!sections.count(key)) {
      throw ConfigError(path + ": unknown section '" + key + "': expected terrain, lidar, triangulation, filters or decimation");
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
