#include "itmnav/spatial/mesh_distance.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "embree_scene.h"
#include "itmnav/core/distance.h"

namespace itmnav::spatial {

struct MeshDistance::Impl {
  explicit Impl(const TriangleMesh& m) : mesh(m), embree(m) {}
  const TriangleMesh& mesh;
  detail::EmbreeScene embree;
};

namespace {

struct QueryState {
  const TriangleMesh* mesh;
  Point p;
  double best;
  int triangle = -1;
};

bool closestTriangle(RTCPointQueryFunctionArguments* args) {
  auto* st = static_cast<QueryState*>(args->userPtr);
  const auto& t = st->mesh->triangles[args->primID];
  const double d = pointTriangleDistance(st->p, st->mesh->vertices[t[0]], st->mesh->vertices[t[1]], st->mesh->vertices[t[2]]);
  if (d < st->best) {
    st->best = d;
    st->triangle = static_cast<int>(args->primID);
    args->query->radius = static_cast<float>(d) * 1.0001f + 1e-6f;  // float BVH: never cut the true one
    return true;
  }
  return false;
}

}  // namespace

MeshDistance::MeshDistance(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
MeshDistance::~MeshDistance() = default;

double MeshDistance::distance(const Point& p, double max_radius) const { return closest(p, max_radius).distance; }

MeshDistance::Closest MeshDistance::closest(const Point& p, double max_radius) const {
  RTCPointQuery q;
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
  q.time = 0;
  q.radius = std::isfinite(max_radius) ? static_cast<float>(max_radius) : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  QueryState st{&impl_->mesh, p, std::numeric_limits<double>::infinity()};
  impl_->embree.api().rtcPointQuery(impl_->embree.scene(), &q, &context, closestTriangle, &st);
  Closest out;
  if (st.triangle < 0 || !(st.best <= max_radius)) return out;
  const Triangle& t = impl_->mesh.triangles[static_cast<std::size_t>(st.triangle)];
  out.point = closestPointOnTriangle(p, impl_->mesh.vertices[t[0]], impl_->mesh.vertices[t[1]], impl_->mesh.vertices[t[2]]);
  out.triangle = st.triangle;
  out.distance = st.best;
  return out;
}

namespace {
double samplePieces(const TriangleMesh& mesh, const Triangle& t, double spacing_m) {
  const Point &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return std::clamp(std::ceil(longest / spacing_m), 1.0, 24.0);
}
}  // namespace

BoundCheck measureBound(const TriangleMesh& reference, const TriangleMesh& mesh, double spacing_m, std::size_t max_samples) {
  BoundCheck out;
  // The sample budget: a coarser spacing rather than unbounded work (k pieces: (k+1)(k+2)/2 samples).
  for (int round = 0; round < 64; ++round) {
    double total = 0;
    for (const auto& t : mesh.triangles) {
      const double k = samplePieces(mesh, t, spacing_m);
      total += (k + 1) * (k + 2) / 2;
    }
    if (total <= static_cast<double>(max_samples)) break;
    spacing_m *= std::max(1.1, std::sqrt(total / static_cast<double>(max_samples)));
  }
  out.spacing_m = spacing_m;
  const MeshDistance to_mesh(mesh), to_reference(reference);
  // Only vertices used by a triangle of the reference are its points.
  std::vector<char> used(reference.vertices.size(), 0);
  for (const auto& t : reference.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  out.forward_max_m = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, reference.vertices.size()), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double acc) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          if (used[i]) acc = std::max(acc, to_mesh.distance(reference.vertices[i]));
        }
        return acc;
      },
      [](double a, double b) { return std::max(a, b); });
  struct Acc {
    double max = 0;
    std::size_t n = 0;
  };
  const Acc rev = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, mesh.triangles.size()), Acc{},
      [&](const tbb::blocked_range<std::size_t>& r, Acc acc) {
        for (std::size_t f = r.begin(); f < r.end(); ++f) {
          const auto& t = mesh.triangles[f];
          const Point &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
          const double pieces = samplePieces(mesh, t, spacing_m);
          const auto k = static_cast<unsigned>(pieces);
          for (unsigned i = 0; i <= k; ++i) {
            for (unsigned j = 0; j <= k - i; ++j) {
              const Point p = a + (b - a) * (i / pieces) + (c - a) * (j / pieces);
              acc.max = std::max(acc.max, to_reference.distance(p));
              ++acc.n;
            }
          }
        }
        return acc;
      },
      [](Acc x, Acc y) { return Acc{std::max(x.max, y.max), x.n + y.n}; });
  out.reverse_max_m = rev.max;
  out.reverse_samples = rev.n;
  return out;
}

}  // namespace itmnav::spatial
