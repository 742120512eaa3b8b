// A world on disk: DIR/world.ply (true surface), DIR/global_dem.tif (global map),
// DIR/world.json (preset, seed, extent, features, rocks, file names).
#pragma once

#include <string>

#include "itmnav/sim/terrain.h"

namespace itmnav::sim {

struct WorldFiles {
  static constexpr const char* kMesh = "world.ply";
  static constexpr const char* kGlobalDem = "global_dem.tif";
  static constexpr const char* kDescription = "world.json";
  static constexpr const char* kDemIdKey = "ITMNAV_WORLD_ID";
  /// True for the names writeWorld() writes (a folder holding anything else is not replaced).
  static bool isWorldFile(const std::string& name) { return name == kMesh || name == kGlobalDem || name == kDescription; }
};

/// Writes the three files into a temporary folder beside DIR and swaps it into place whole
/// (io::StagedFolder): DIR is always the old world or the complete new one. Each file carries
/// the world's id (world.json "world_id", a `world_id` comment in world.ply, the metadata item
/// ITMNAV_WORLD_ID of global_dem.tif): a hash of the world's content.
void writeWorld(const std::string& dir, const World& world);
/// Reads a world written by writeWorld(). Throws FileError / ParseError naming the file, and
/// ParseError when the files carry different world ids (a folder mixing two worlds).
World readWorld(const std::string& dir);

/// The content hash writeWorld() stamps on every file: 16 hex digits.
std::string worldId(const World& world);

}  // namespace itmnav::sim
