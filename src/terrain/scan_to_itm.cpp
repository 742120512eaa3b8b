#include "itmnav/terrain/scan_to_itm.h"

#include <chrono>

#include "itmnav/terrain/mesh_distance.h"

namespace itmnav::terrain {
namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
}  // namespace

ItmPipelineResult buildItmFromScan(const PolarScan& scan, const ItmPipelineOptions& o) {
  ItmPipelineResult r;
  const auto t0 = Clock::now();
  TriangulationStats ts;
  const PolarMesh full = triangulatePolar(scan, o.triangulation, &ts);
  const double t_tri = msSince(t0);
  const auto t1 = Clock::now();
  FilterStats fs;
  r.filtered = filterArtifacts(full, o.filters, &fs);
  const double t_filter = msSince(t1);
  const auto t2 = Clock::now();
  DecimationStats ds;
  r.decimated = decimate(r.filtered, o.decimation, &ds);
  const double t_dec = msSince(t2);
  const double total = msSince(t0);
  auto ratio = [](std::size_t out, std::size_t in) { return in ? 1.0 - double(out) / double(in) : 0.0; };
  nlohmann::json& j = r.report;
  j["input_points"] = scan.samples.size();
  j["triangulation"] = {{"method", ts.method}, {"full_turn", ts.full_turn}, {"duplicates_merged", ts.duplicates_merged}};
  if (!ts.grid_rejected.empty()) j["triangulation"]["grid_rejected"] = ts.grid_rejected;
  j["triangles_delaunay"] = full.triangleCount();
  j["removed_by_filter"] = {{"range_ratio", fs.range_ratio}, {"perimeter", fs.perimeter}, {"incidence", fs.incidence}};
  j["triangles_filtered"] = r.filtered.triangleCount();
  j["vertices_filtered"] = r.filtered.vertexCount();
  j["vertices_out"] = r.decimated.vertexCount();
  j["triangles_out"] = r.decimated.triangleCount();
  j["decimation_ratio_points"] = ratio(r.decimated.vertexCount(), r.filtered.vertexCount());
  j["decimation_ratio_triangles"] = ratio(r.decimated.triangleCount(), r.filtered.triangleCount());
  j["target_ratio"] = o.decimation.target_ratio;
  j["reached_target"] = ds.reached_target;
  j["max_error_bound_m"] = o.decimation.max_error_m;
  j["bound"] = o.decimation.along_line_of_sight ? "both" : "points";
  j["timings_ms"] = {{"triangulate", t_tri}, {"filter", t_filter}, {"decimate", t_dec}, {"total", total}};
  if (o.verify && r.decimated.triangleCount() > 0) {
    const auto t3 = Clock::now();
    const BoundCheck b = measureBound(r.filtered.mesh, r.decimated.mesh, o.verify_spacing_m);
    j["max_error_m"] = b.forward_max_m;
    j["max_error_reverse_m"] = b.reverse_max_m;
    j["reverse_samples"] = b.reverse_samples;
    j["timings_ms"]["verify"] = msSince(t3);
  } else {
    j["max_error_m"] = nullptr;
    j["max_error_reverse_m"] = nullptr;
  }
  return r;
}

}  // namespace itmnav::terrain
