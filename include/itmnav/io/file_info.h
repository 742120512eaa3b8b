// A JSON summary of any scan, mesh or DEM the library can read (`itmnav info`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "itmnav/core/types.h"

namespace itmnav::io {

/// {"file", "kind": "scan"|"mesh"|"point_cloud"|"dem", "format", counts, "bounds": {min, max}}.
/// Scans report `returns`, `organized`, `rows`, `cols`, `sensor`, `sensor_pose`, range min/max;
/// meshes `vertices`, `triangles`, attribute names; DEMs `cols`, `rows`, `cell_size`, `missing`.
/// Throws FileError / ParseError when the file is none of these or is malformed.
nlohmann::json describeFile(const std::string& path);

nlohmann::json boundsToJson(const Bounds& bounds);

}  // namespace itmnav::io
