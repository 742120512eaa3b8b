#include "itmnav/report/json.h"

#include <cmath>

namespace itmnav::report {

nlohmann::json toJson(const Point& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::json pointsToJson(const std::vector<Point>& points) {
  nlohmann::json a = nlohmann::json::array();
  for (const Point& p : points) a.push_back(toJson(p));
  return a;
}

nlohmann::json toJson(const terrain::ItmReport& r) {
  nlohmann::json j;
  j["input_points"] = r.input_points;
  j["triangulation"] = {{"method", r.triangulation.method},
                        {"full_turn", r.triangulation.full_turn},
                        {"duplicates_merged", r.triangulation.duplicates_merged}};
  if (!r.triangulation.grid_rejected.empty()) j["triangulation"]["grid_rejected"] = r.triangulation.grid_rejected;
  if (!r.triangulation.grid_recovered.empty()) j["triangulation"]["grid_recovered"] = r.triangulation.grid_recovered;
  j["triangles_delaunay"] = r.triangles_delaunay;
  j["removed_by_filter"] = {{"range_ratio", r.removed_by_filter.range_ratio},
                            {"perimeter", r.removed_by_filter.perimeter},
                            {"incidence", r.removed_by_filter.incidence}};
  j["triangles_filtered"] = r.triangles_filtered;
  j["vertices_filtered"] = r.vertices_filtered;
  j["vertices_out"] = r.vertices_out;
  j["triangles_out"] = r.triangles_out;
  j["decimation_ratio_points"] = r.decimation_ratio_points;
  j["decimation_ratio_triangles"] = r.decimation_ratio_triangles;
  j["target_ratio"] = r.target_ratio;
  j["reached_target"] = r.reached_target;
  j["bound"] = r.bound_both_ways ? "both" : "points";
  j["bound_covers"] = "filtered points (vertices_filtered: the returns the filters kept a triangle of)";
  j["max_error_bound_m"] = r.max_error_bound_m;
  j["max_error_m"] = r.max_error_m;
  j["max_error_reverse_m"] = nullptr;
  j["timings_ms"] = {{"triangulate", r.timings_ms.triangulate},
                     {"filter", r.timings_ms.filter},
                     {"decimate", r.timings_ms.decimate},
                     {"total", r.timings_ms.total}};
  return j;
}

void addVerification(nlohmann::json& j, const spatial::BoundCheck& b, double verify_ms) {
  j["verified_max_error_m"] = b.forward_max_m;
  j["verified_max_error_reverse_m"] = b.reverse_max_m;
  j["max_error_reverse_m"] = b.reverse_max_m;
  j["reverse_samples"] = b.reverse_samples;
  j["reverse_sample_spacing_m"] = b.spacing_m;  // coarser than --verify-spacing when the sample budget required
  j["timings_ms"]["verify"] = verify_ms;
}

nlohmann::json planToJson(const planning::PlanResult& r, const terrain::Itm& itm) {
  nlohmann::json j = {{"status", planning::statusName(r.status)},
                      {"message", r.message},
                      {"cells", r.cells},
                      {"waypoints", pointsToJson(r.waypoints)},
                      {"spline", pointsToJson(r.spline)},
                      {"smoothing", planning::smoothingName(r.smoothing)},
                      {"length_m", r.stats.length_m},
                      {"euclidean_m", r.stats.euclidean_m},
                      {"n_points", r.waypoints.size()},
                      {"n_triangles", itm.cellCount()},
                      {"max_slope_deg", r.stats.max_slope_deg},
                      {"weighted_slope_deg", r.stats.weighted_slope_deg},
                      {"cost", r.stats.cost},
                      {"nodes_expanded", r.stats.nodes_expanded},
                      {"footprints_computed", r.stats.footprints_computed},
                      {"time_ms", r.stats.time_ms},
                      {"setup_ms", r.stats.setup_ms},
                      {"start_snapped", r.start_requested.has_value()}};
  if (r.status == planning::PlanStatus::ok || r.start_requested) {
    j["start"] = toJson(r.start);
    j["goal"] = toJson(r.goal);
  }
  if (r.start_requested) {
    j["start_requested"] = toJson(*r.start_requested);
    j["start_snap_distance_m"] = std::hypot(r.start.x() - r.start_requested->x(), r.start.y() - r.start_requested->y());
    j["euclidean_snapped_m"] = r.stats.euclidean_snapped_m;
  }
  return j;
}

}  // namespace itmnav::report
