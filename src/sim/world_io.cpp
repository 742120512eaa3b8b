#include "itmnav/sim/world_io.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/dem_io.h"
#include "itmnav/io/ply.h"
#include "itmnav/io/text_parsing.h"
#include "itmnav/sim/random.h"

namespace itmnav::sim {

namespace fs = std::filesystem;

std::string worldId(const World& world) {
  std::uint64_t h = hashCombine(std::hash<std::string>{}(world.preset), world.seed);
  auto add = [&h](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = hashCombine(h, bits);
  };
  for (const auto& v : world.mesh.vertices) add(v.x()), add(v.y()), add(v.z());
  for (const auto& t : world.mesh.triangles) h = hashCombine(h, (std::uint64_t(t[0]) << 42) ^ (std::uint64_t(t[1]) << 21) ^ std::uint64_t(t[2]));
  for (double z : world.global_dem.z) add(z);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

void writeWorld(const std::string& dir, const World& world) {
  io::StagedFolder folder(dir, WorldFiles::isWorldFile);
  const fs::path staged = folder.path();
  const std::string id = worldId(world);
  io::PlyWriteOptions ply;
  ply.comments = {"itmnav world preset=" + world.preset + " seed=" + std::to_string(world.seed), "world_id " + id};
  io::writePly((staged / WorldFiles::kMesh).string(), world.mesh, ply);
  Dem dem = world.global_dem;
  dem.metadata[WorldFiles::kDemIdKey] = id;
  io::writeDemGeoTiff((staged / WorldFiles::kGlobalDem).string(), dem);
  nlohmann::json j = {{"format", "itmnav-world"},
                      {"version", 1},
                      {"world_id", id},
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
  io::AtomicFile file((staged / WorldFiles::kDescription).string(), false);
  file.stream() << j.dump(1) << "\n";
  file.commit();
  folder.commit();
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
  const std::string mesh_path = (fs::path(dir) / j.value("mesh", WorldFiles::kMesh)).string();
  const std::string dem_path = (fs::path(dir) / j.value("global_dem", WorldFiles::kGlobalDem)).string();
  std::vector<std::string> comments;
  w.mesh = io::readPly(mesh_path, &comments);
  w.global_dem = io::readDem(dem_path);
  // Every file of one world carries its id (worlds written before ids existed carry none).
  const std::string id = j.value("world_id", std::string());
  if (!id.empty()) {
    std::string mesh_id = "none";
    for (const auto& c : comments)
      if (c.rfind("world_id ", 0) == 0) mesh_id = c.substr(9);
    const auto dem_it = w.global_dem.metadata.find(WorldFiles::kDemIdKey);
    const std::string dem_id = dem_it == w.global_dem.metadata.end() ? "none" : dem_it->second;
    if (mesh_id != id) throw ParseError({mesh_path, std::nullopt, std::nullopt}, "world_id", "the id of " + json_path + ", " + id, mesh_id);
    if (dem_id != id) throw ParseError({dem_path, std::nullopt, std::nullopt}, "world_id", "the id of " + json_path + ", " + id, dem_id);
  }
  return w;
}

}  // namespace itmnav::sim
