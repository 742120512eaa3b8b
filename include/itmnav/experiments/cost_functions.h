// Paper Fig. 10 as numbers: on the global map (the 1 m DEM as an ITM), the direct line and the
// paths of four cost functions (shortest acceptable, low slope cost, high slope cost, rover
// footprint), their lengths and slopes side by side.
#pragma once

#include <nlohmann/json.hpp>

#include "itmnav/planning/planner.h"
#include "itmnav/sim/terrain.h"

namespace itmnav::experiments {

struct CostFunctionsOptions {
  std::uint64_t seed = 1;
  Point from = Point(3, 4, NAN), to = Point(57, 26, NAN);  ///< across the MET preset's hill
  sim::TerrainOptions terrain;
  planning::RoverModel rover;
  double high_slope_weight = 10;  ///< "weights flat terrain much higher than distance"
};

/// Also usable on any DEM: `runCostFunctions(dem, options)`.
nlohmann::json runCostFunctions(const CostFunctionsOptions& options);
nlohmann::json runCostFunctions(const Dem& dem, const CostFunctionsOptions& options);
std::string formatCostFunctions(const nlohmann::json& result);

}  // namespace itmnav::experiments
