// JSON forms of the typed results the algorithms return (the algorithm modules carry no JSON).
// Field names are a contract with users' scripts: they may only grow.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "itmnav/planning/planner.h"
#include "itmnav/spatial/mesh_distance.h"
#include "itmnav/terrain/scan_to_itm.h"

namespace itmnav::report {

/// [x, y, z]
nlohmann::json toJson(const Point& point);
/// [[x, y, z], ...]
nlohmann::json pointsToJson(const std::vector<Point>& points);

/// `itmnav mesh --report`: input_points, triangulation {method, full_turn, duplicates_merged,
/// grid_rejected?}, triangles_delaunay, removed_by_filter {range_ratio, perimeter, incidence},
/// triangles_filtered, vertices_filtered, vertices_out, triangles_out, decimation_ratio_points,
/// decimation_ratio_triangles, target_ratio, reached_target, bound, bound_covers,
/// max_error_bound_m, max_error_m (held by construction), max_error_reverse_m (null unless
/// verified), timings_ms {triangulate, filter, decimate, total}.
nlohmann::json toJson(const terrain::ItmReport& report);

/// Adds an independent measurement of the bound to a report made by toJson(ItmReport):
/// verified_max_error_m, verified_max_error_reverse_m, reverse_samples, timings_ms.verify.
void addVerification(nlohmann::json& report, const spatial::BoundCheck& check, double verify_ms);

/// PATH.json: status, message, cells, waypoints, spline, smoothing, length_m, euclidean_m (from
/// the requested start), n_points, n_triangles, max_slope_deg, weighted_slope_deg, cost,
/// nodes_expanded, footprints_computed, time_ms, setup_ms, start_snapped, start, goal, and
/// with a snapped start start_requested, start_snap_distance_m, euclidean_snapped_m.
nlohmann::json planToJson(const planning::PlanResult& result, const terrain::Itm& itm);

/// The options an edge cost depends on: cost, area_term and rover {every RoverModel field}.
/// What a viewer needs to ask the same cost model the planner used.
nlohmann::json costOptionsToJson(const planning::PlannerOptions& options);
/// Reads costOptionsToJson()'s form back over defaults; throws ParseError naming `where` and
/// the field on a missing or mistyped one.
planning::PlannerOptions costOptionsFromJson(const nlohmann::json& j, const std::string& where);

/// min_range_ratio, max_perimeter_m, max_incidence_deg; and back (missing fields keep their
/// defaults; a mistyped one is a ParseError naming `where`).
nlohmann::json toJson(const terrain::FilterOptions& filters);
terrain::FilterOptions filterOptionsFromJson(const nlohmann::json& j, const std::string& where);

/// distance_m, theta_deg, phi_deg, roughness_m, footprint_cells, alpha, beta, gamma,
/// area_term, cost (null when infinite), footprint, cleared.
nlohmann::json toJson(const planning::EdgeTerms& terms);

}  // namespace itmnav::report
