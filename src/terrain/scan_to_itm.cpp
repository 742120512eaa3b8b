#include "itmnav/terrain/scan_to_itm.h"

#include <chrono>

namespace itmnav::terrain {
namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
double removedShare(std::size_t out, std::size_t in) { return in ? 1.0 - double(out) / double(in) : 0.0; }
}  // namespace

ItmPipelineResult buildItmFromScan(const PolarScan& scan, const ItmPipelineOptions& o) {
  ItmPipelineResult r;
  ItmReport& rep = r.report;
  const auto t0 = Clock::now();
  {
    // The full mesh is freed once filtered: the decimation's arrays then reuse its memory
    // instead of faulting in fresh pages (on a million-point scan, 76 MB; its azimuth order
    // took ~28 ms instead of ~37).
    const PolarMesh full = triangulatePolar(scan, o.triangulation, &rep.triangulation);
    rep.timings_ms.triangulate = msSince(t0);
    rep.triangles_delaunay = full.triangleCount();
    const auto t1 = Clock::now();
    r.filtered = filterArtifacts(full, o.filters, &rep.removed_by_filter);
    rep.timings_ms.filter = msSince(t1);
  }
  const auto t2 = Clock::now();
  DecimationStats ds;
  r.decimated = decimate(r.filtered, o.decimation, &ds);
  rep.timings_ms.decimate = msSince(t2);
  rep.timings_ms.total = msSince(t0);

  rep.input_points = scan.samples.size();
  rep.vertices_filtered = r.filtered.vertexCount();
  rep.triangles_filtered = r.filtered.triangleCount();
  rep.vertices_out = r.decimated.vertexCount();
  rep.triangles_out = r.decimated.triangleCount();
  rep.decimation_ratio_points = removedShare(rep.vertices_out, rep.vertices_filtered);
  rep.decimation_ratio_triangles = removedShare(rep.triangles_out, rep.triangles_filtered);
  rep.target_ratio = o.decimation.target_ratio;
  rep.reached_target = ds.reached_target;
  rep.max_error_bound_m = o.decimation.max_error_m;
  rep.max_error_m = ds.max_assigned_error_m;
  rep.bound = o.decimation.bound;
  rep.bound_both_ways = o.decimation.bound != DecimationBound::points;
  return r;
}

}  // namespace itmnav::terrain
