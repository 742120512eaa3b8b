#include "azimuth_order.h"

#include <algorithm>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace itmnav::terrain::detail {
namespace {

/// Stretches of the azimuth range: 1024 puts about one column of a sick360 scan in each; the
/// time barely changed between 32 and 1024 stretches.
constexpr int kStretches = 1024;

/// A stable counting sort: the new place of each item given its key in [0, keys).
std::vector<int> placesByKey(const std::vector<int>& key, int keys) {
  std::vector<int> next(static_cast<std::size_t>(keys) + 1, 0);
  for (int k : key) ++next[static_cast<std::size_t>(k) + 1];
  for (int k = 0; k < keys; ++k) next[k + 1] += next[k];
  std::vector<int> place(key.size());
  for (std::size_t i = 0; i < key.size(); ++i) place[i] = next[key[i]]++;
  return place;
}

}  // namespace

AzimuthOrder azimuthOrder(const PolarMesh& in) {
  const std::size_t nv = in.vertexCount(), nt = in.triangleCount();
  std::vector<char> used(nv, 0);
  for (const Triangle& t : in.mesh.triangles)
    for (int k = 0; k < 3; ++k) used[t[k]] = 1;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) lo = std::min(lo, in.azimuth[v]), hi = std::max(hi, in.azimuth[v]);
  const double span = std::max(hi - lo, 1e-12);
  AzimuthOrder out;
  out.least = lo;
  out.span = span;
  std::vector<int> stretch(nv);
  for (std::size_t v = 0; v < nv; ++v)
    stretch[v] = used[v] ? std::min(kStretches - 1, static_cast<int>((in.azimuth[v] - lo) / span * kStretches)) : kStretches;
  const std::vector<int> local = placesByKey(stretch, kStretches + 1);
  out.to_input.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) out.to_input[local[v]] = static_cast<int>(v);

  PolarMesh& m = out.mesh;
  m.full_turn = in.full_turn;
  m.sensor_pose = in.sensor_pose;
  m.mesh.vertices.resize(nv);
  m.azimuth.resize(nv);
  m.elevation.resize(nv);
  // Not the ranges and sample indices: the decimation never reads them (its output is in the
  // input's numbering, with the input's), and on a million points they are 12 MB of fresh
  // memory to fault in.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const int v = out.to_input[i];
      m.mesh.vertices[i] = in.mesh.vertices[v];
      m.azimuth[i] = in.azimuth[v];
      m.elevation[i] = in.elevation[v];
    }
  });

  std::vector<int> first_stretch(nt);  // the stretch of a triangle's first vertex is its least
  for (std::size_t t = 0; t < nt; ++t) {
    const Triangle& x = in.mesh.triangles[t];
    first_stretch[t] = std::min({stretch[x[0]], stretch[x[1]], stretch[x[2]]});
  }
  const std::vector<int> place = placesByKey(first_stretch, kStretches + 1);
  m.mesh.triangles.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const Triangle& x = in.mesh.triangles[t];
    m.mesh.triangles[place[t]] = Triangle(local[x[0]], local[x[1]], local[x[2]]);
  }
  return out;
}

}  // namespace itmnav::terrain::detail
