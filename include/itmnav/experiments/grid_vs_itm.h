// Paper §4.1 as a measurement: the ITM of a scan against a regular grid with the same storage
// (as many cells as the ITM has points, over the square the effective range spans), both
// compared with the true terrain on a 10 cm lattice; and how many grid cells are fictitious
// (no return falls in them: shadows, out of range).
#pragma once

#include <nlohmann/json.hpp>

#include "itmnav/sim/terrain.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::experiments {

struct GridVsItmOptions {
  int scans = 20;
  std::uint64_t seed = 1;
  double effective_range_m = 15.0;  ///< paper: a 15 m scan and its 30 m x 30 m grid
  sim::TerrainOptions terrain;
  terrain::ItmPipelineOptions pipeline;
};

nlohmann::json runGridVsItm(const GridVsItmOptions& options);
std::string formatGridVsItm(const nlohmann::json& result);

}  // namespace itmnav::experiments
