// The terrain-modelling pipeline of paper §4 in one call: polar triangulation, the three
// filters and bounded decimation. It returns typed counts and timings; an independent
// measurement of the bound is `spatial::measureBound` (itmnav mesh --verify), and the JSON
// form of the report is written by `report::toJson`.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "itmnav/terrain/artifact_filters.h"
#include "itmnav/terrain/decimation.h"
#include "itmnav/terrain/polar_triangulation.h"

namespace itmnav::terrain {

struct ItmPipelineOptions {
  TriangulationOptions triangulation;
  FilterOptions filters;
  DecimationOptions decimation;
};

struct ItmPipelineTimings {
  double triangulate = 0, filter = 0, decimate = 0, total = 0;  ///< milliseconds
};

/// What the pipeline did. Counts of points are of the filtered mesh's vertices unless named
/// otherwise: the bound covers the filtered points (those the filters kept a triangle of), not
/// raw returns the filters dropped.
struct ItmReport {
  std::size_t input_points = 0;  ///< returns in the scan
  TriangulationStats triangulation;
  std::size_t triangles_delaunay = 0;
  FilterStats removed_by_filter;
  std::size_t vertices_filtered = 0, triangles_filtered = 0;
  std::size_t vertices_out = 0, triangles_out = 0;
  double decimation_ratio_points = 0;     ///< 1 - vertices_out / vertices_filtered
  double decimation_ratio_triangles = 0;  ///< 1 - triangles_out / triangles_filtered
  double target_ratio = 0;
  bool reached_target = false;
  double max_error_bound_m = 0;  ///< the bound asked for
  /// The largest distance of a filtered point to the ITM that the decimation accepted, as its
  /// own checks measured it: by construction <= max_error_bound_m.
  double max_error_m = 0;
  bool bound_both_ways = true;
  DecimationBound bound = DecimationBound::both;  ///< in which sense (both: Euclidean)
  ItmPipelineTimings timings_ms;
};

struct ItmPipelineResult {
  PolarMesh filtered;   ///< after the filters, before decimation
  PolarMesh decimated;  ///< the ITM, sensor frame
  ItmReport report;
};

ItmPipelineResult buildItmFromScan(const PolarScan& scan, const ItmPipelineOptions& options = {});

}  // namespace itmnav::terrain
