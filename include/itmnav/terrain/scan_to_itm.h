// The terrain-modelling pipeline of paper §4 in one call: polar triangulation, the three
// filters, bounded decimation, and (optionally) an independent measurement of the bound.
#pragma once

#include <nlohmann/json.hpp>

#include "itmnav/terrain/artifact_filters.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/terrain/polar_triangulation.h"

namespace itmnav::terrain {

struct ItmPipelineOptions {
  TriangulationOptions triangulation;
  FilterOptions filters;
  DecimationOptions decimation;
  bool verify = true;             ///< measure both bound directions (not part of the timings)
  double verify_spacing_m = 0.05; ///< sample spacing on the decimated surface for the reverse check
};

struct ItmPipelineResult {
  PolarMesh filtered;   ///< after the filters, before decimation
  PolarMesh decimated;  ///< the ITM, sensor frame
  nlohmann::json report;
};

/// Report fields: input_points, triangulation (method, full_turn, duplicates_merged),
/// triangles_delaunay, removed_by_filter {range_ratio, perimeter, incidence},
/// triangles_filtered, vertices_filtered, vertices_out, triangles_out,
/// decimation_ratio_points (1 - vertices_out / vertices_filtered), decimation_ratio_triangles,
/// target_ratio, reached_target, max_error_bound_m, max_error_m (filtered points to the ITM),
/// max_error_reverse_m (ITM samples to the filtered mesh), timings_ms {triangulate, filter,
/// decimate, total, verify}.
ItmPipelineResult buildItmFromScan(const PolarScan& scan, const ItmPipelineOptions& options = {});

}  // namespace itmnav::terrain
