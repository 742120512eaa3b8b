#include "itmnav/terrain/artifact_filters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "itmnav/core/errors.h"

namespace itmnav::terrain {

PolarMesh filterArtifacts(const PolarMesh& in, const FilterOptions& o, FilterStats* stats) {
  if (!(o.min_range_ratio >= 0 && o.min_range_ratio <= 1)) throw InvalidArgument("filters.min_range_ratio must be in [0, 1]");
  if (!(o.max_perimeter_m > 0)) throw InvalidArgument("filters.max_perimeter_m must be > 0");
  if (!(o.max_incidence_deg > 0 && o.max_incidence_deg <= 90)) throw InvalidArgument("filters.max_incidence_deg must be in (0, 90]");
  FilterStats local;
  FilterStats& st = stats ? *stats : local;
  st = {};
  const double cos_max = std::cos(o.max_incidence_deg * M_PI / 180);
  // Each triangle's verdict on its own (in parallel: five square roots each, and on a Delaunay
  // mesh of a million points every vertex read a cache miss), then counted and kept in order.
  enum : std::uint8_t { kKept, kRangeRatio, kPerimeter, kIncidence };
  std::vector<std::uint8_t> verdict(in.triangleCount());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, in.triangleCount(), 8192), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const auto& tri = in.mesh.triangles[t];
      const double r0 = in.range[tri[0]], r1 = in.range[tri[1]], r2 = in.range[tri[2]];
      if (std::min({r0, r1, r2}) < o.min_range_ratio * std::max({r0, r1, r2})) {
        verdict[t] = kRangeRatio;
        continue;
      }
      const Point& a = in.mesh.vertices[tri[0]];
      const Point& b = in.mesh.vertices[tri[1]];
      const Point& c = in.mesh.vertices[tri[2]];
      if ((b - a).norm() + (c - b).norm() + (a - c).norm() > o.max_perimeter_m) {
        verdict[t] = kPerimeter;
        continue;
      }
      // Incidence: normal against the line of sight to the centroid (the sensor is the origin).
      const Vector n = (b - a).cross(c - a);
      const Point centroid = (a + b + c) / 3;
      const double denom = n.norm() * centroid.norm();
      verdict[t] = denom == 0 || std::abs(n.dot(centroid)) < cos_max * denom ? kIncidence : kKept;
    }
  });
  std::vector<int> keep;
  keep.reserve(in.triangleCount());
  for (std::size_t t = 0; t < in.triangleCount(); ++t) {
    switch (verdict[t]) {
      case kRangeRatio: ++st.range_ratio; break;
      case kPerimeter: ++st.perimeter; break;
      case kIncidence: ++st.incidence; break;
      default: keep.push_back(static_cast<int>(t));
    }
  }
  st.kept = keep.size();
  return subsetTriangles(in, keep);
}

}  // namespace itmnav::terrain
