#include "itmnav/sim/world_io.h"

#include <filesystem>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/text_parsing.h"

namespace itmnav::sim {

namespace fs = std::filesystem;

void writeWorld(const std::string& dir, const World& world) {
  io::ensureDirectory(dir);
  io::PlyWriteOptions ply;
  ply.comments = {"itmnav world preset=" + world.preset + " seed=" + std::to_string(world.seed)};
  io::writePly((fs::path(dir) / WorldFiles::kMesh).string(), world.mesh, ply);
  io::writeDemGeoTiff((fs::path(dir) / WorldFiles::kGlobalDem).string(), world.global_dem);
  nlohmann::json j = {{"format", "itmnav-world"},
                      {"version", 1},
                      {"preset", world.preset},
                      {"seed", world.seed},
                      {"width_m", world.width_m},
                      {"depth_m", world.depth_m},
                      {"frame", "local: x east, y north, z up, (0,0) at the south-west corner"},
                      {"mesh", WorldFiles::kMesh},
                      {"mesh_vertices", world.mesh.vertices.size()},
                      {"mesh_triangles", world.mesh.triangles.size()},
                      {"global_dem", WorldFiles::kGlobalDem},
                      {"global_dem_cell_m", world.global_dem.cell_x},
                      {"n_rocks", world.rocks.size()},
                      {"features", world.features}};
  io::AtomicFile file((fs::path(dir) / WorldFiles::kDescription).string(), false);
  file.stream() << j.dump(1) << "\n";
  file.commit();
}

World readWorld(const std::string& dir) {
  const std::string json_path = (fs::path(dir) / WorldFiles::kDescription).string();
  if (!fs::is_directory(dir)) throw FileError(dir, "not a world directory (run 'itmnav terrain' to make one)");
  const std::string text = io::readWholeFile(json_path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw ParseError({json_path, std::nullopt, static_cast<std::int64_t>(e.byte)}, "json", "valid JSON", e.what());
  }
  World w;
  try {
    if (j.at("format") != "itmnav-world") throw ParseError({json_path, std::nullopt, std::nullopt}, "format", "'itmnav-world'", j.at("format").dump());
    w.preset = j.at("preset").get<std::string>();
    w.seed = j.at("seed").get<std::uint64_t>();
    w.width_m = j.at("width_m").get<double>();
    w.depth_m = j.at("depth_m").get<double>();
    w.features = j.value("features", nlohmann::json::object());
    for (const auto& r : w.features.value("rocks", nlohmann::json::array())) {
      w.rocks.push_back({Point(r.at(0), r.at(1), r.at(2)), r.at(3).get<double>(), r.at(4).get<double>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw ParseError({json_path, std::nullopt, std::nullopt}, "world description", "the itmnav-world fields", e.what());
  }
  w.mesh = io::readPly((fs::path(dir) / j.value("mesh", WorldFiles::kMesh)).string());
  w.global_dem = io::readDem((fs::path(dir) / j.value("global_dem", WorldFiles::kGlobalDem)).string());
  return w;
}

}  // namespace itmnav::sim
