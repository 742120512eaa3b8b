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
};

/// Writes the three files (each atomically), creating DIR if needed.
void writeWorld(const std::string& dir, const World& world);
/// Reads a world written by writeWorld(). Throws FileError / ParseError naming the file.
World readWorld(const std::string& dir);

}  // namespace itmnav::sim
