#include "itmnav/report/json.h"

#include <cmath>
#include <type_traits>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"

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
                        {"duplicates_merged", r.triangulation.duplicates_merged},
                        {"returns", r.triangulation.returns}};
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
  j["bound"] = terrain::decimationBoundName(r.bound);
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

namespace {
// Every RoverModel field, by name, for both directions.
template <typename F>
void forEachRoverField(planning::RoverModel& r, F&& f) {
  f("footprint_radius_m", r.footprint_radius_m);
  f("width_m", r.width_m);
  f("length_m", r.length_m);
  f("theta_min_deg", r.theta_min_deg);
  f("theta_max_deg", r.theta_max_deg);
  f("phi_max_deg", r.phi_max_deg);
  f("delta_max_m", r.delta_max_m);
  f("ka", r.ka);
  f("slope_max_deg", r.slope_max_deg);
  f("slope_weight", r.slope_weight);
  f("hard_cell_slope_deg", r.hard_cell_slope_deg);
  f("wall_min_area_m2", r.wall_min_area_m2);
  f("min_hole_m", r.min_hole_m);
  f("exact_footprint", r.exact_footprint);
}

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json costOptionsToJson(const planning::PlannerOptions& o) {
  nlohmann::json rover;
  planning::RoverModel r = o.rover;
  forEachRoverField(r, [&](const char* key, auto& value) { rover[key] = value; });
  return {{"cost", planning::costKindName(o.cost)}, {"area_term", planning::areaTermName(o.area_term)}, {"rover", rover}};
}

planning::PlannerOptions costOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  const FileLocation at{where, std::nullopt, std::nullopt};
  auto field = [&](const nlohmann::json& obj, const char* key, const std::string& path) -> const nlohmann::json& {
    if (!obj.is_object() || !obj.contains(key)) throw ParseError(at, path, "a value", "nothing");
    return obj.at(key);
  };
  auto text = [&](const nlohmann::json& v, const std::string& path, const char* expected) {
    if (!v.is_string()) throw ParseError(at, path, expected, v.dump());
    return v.get<std::string>();
  };
  planning::PlannerOptions o;
  try {
    o.cost = planning::parseCostKind(text(field(j, "cost", "cost"), "cost", "distance, slope or footprint"));
  } catch (const InvalidArgument&) {
    throw ParseError(at, "cost", "distance, slope or footprint", j["cost"].dump());
  }
  try {
    o.area_term = planning::parseAreaTerm(text(field(j, "area_term", "area_term"), "area_term", "paper, shape or none"));
  } catch (const InvalidArgument&) {
    throw ParseError(at, "area_term", "paper, shape or none", j["area_term"].dump());
  }
  const nlohmann::json& rover = field(j, "rover", "rover");
  forEachRoverField(o.rover, [&](const char* key, auto& value) {
    const std::string path = std::string("rover.") + key;
    const nlohmann::json& v = field(rover, key, path);
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) throw ParseError(at, path, "true or false", v.dump());
    } else if (!v.is_number()) {
      throw ParseError(at, path, "a number", v.dump());
    }
    value = v.get<T>();
  });
  return o;
}

nlohmann::json toJson(const terrain::FilterOptions& f) {
  return {{"min_range_ratio", f.min_range_ratio}, {"max_perimeter_m", f.max_perimeter_m}, {"max_incidence_deg", f.max_incidence_deg}};
}

terrain::FilterOptions filterOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  const FileLocation at{where, std::nullopt, std::nullopt};
  terrain::FilterOptions f;
  if (!j.is_object()) throw ParseError(at, "filters", "an object", j.dump());
  for (auto [key, value] : {std::pair<const char*, double*>{"min_range_ratio", &f.min_range_ratio},
                            {"max_perimeter_m", &f.max_perimeter_m},
                            {"max_incidence_deg", &f.max_incidence_deg}}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_number()) throw ParseError(at, std::string("filters.") + key, "a number", j[key].dump());
    *value = j[key].get<double>();
  }
  return f;
}

nlohmann::json toJson(const planning::EdgeTerms& t) {
  return {{"distance_m", t.distance_m},   {"theta_deg", t.theta / kDegree}, {"phi_deg", t.phi / kDegree},
          {"roughness_m", t.roughness_m}, {"footprint_cells", t.footprint_cells}, {"alpha", finiteOrNull(t.alpha)},
          {"beta", finiteOrNull(t.beta)}, {"gamma", finiteOrNull(t.gamma)},     {"area_term", t.area_term},
          {"cost", finiteOrNull(t.cost)}, {"footprint", t.footprint},            {"cleared", t.cleared}};
}

}  // namespace itmnav::report
