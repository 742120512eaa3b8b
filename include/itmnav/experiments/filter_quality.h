// What the three filters get right, measured on simulated scans against the true surface:
// precision = share of the kept triangle area that lies on the true surface; coverage = share
// of the truly visible surface (Delaunay triangles that lie on it) still covered after the
// filters. Both within an effective range. A triangle lies on the true surface when the ray
// from the sensor through its centroid and edge midpoints meets the true surface where the
// triangle is (within 5 cm + 0.5 % of the range).
#pragma once

#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/artifact_filters.h"

namespace itmnav::experiments {

struct FilterQualityOptions {
  int scans = 20;
  std::uint64_t seed = 1;
  double effective_range_m = 15.0;
  sim::TerrainOptions terrain;
  /// Filter settings to compare; empty: the defaults and each threshold moved both ways.
  std::vector<terrain::FilterOptions> settings;
};

nlohmann::json runFilterQuality(const FilterQualityOptions& options);
std::string formatFilterQuality(const nlohmann::json& result);

}  // namespace itmnav::experiments
