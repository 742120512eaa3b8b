#include "itmnav/spatial/ray_caster.h"

#include <embree3/rtcore.h>

#include <limits>
#include <string>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "embree_scene.h"

namespace itmnav::spatial {

struct RayCaster::Impl {
  explicit Impl(const TriangleMesh& mesh) : embree(mesh) {}
  detail::EmbreeScene embree;
};

RayCaster::RayCaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>(mesh)), bounds_(meshBounds(mesh)) {}

RayCaster::~RayCaster() = default;

std::optional<RayHit> RayCaster::cast(const Point& origin, const Vector& direction, double t_max,
                                      double t_min) const {
  // Embree asserts on an invalid ray (a NaN mast height once aborted `itmnav scan`): refuse it.
  constexpr double kFloatLimit = 1e30;
  auto finite = [](const Eigen::Vector3d& v) { return v.allFinite() && v.cwiseAbs().maxCoeff() < kFloatLimit; };
  if (!finite(origin) || !finite(direction) || !(direction.squaredNorm() > 0) || !(t_min >= 0) || !(t_max >= t_min)) {
    throw InvalidArgument("ray cast: the ray (origin " + std::to_string(origin.x()) + ", " + std::to_string(origin.y()) + ", " +
                          std::to_string(origin.z()) + ") is not finite or its range is empty");
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = static_cast<float>(t_min);
  rh.ray.tfar = static_cast<float>(t_max);
  rh.ray.mask = 0xFFFFFFFFu;  // all ones: Debian's Embree is built with ray masks enabled
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  impl_->embree.api().rtcIntersect1(impl_->embree.scene(), &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.distance = rh.ray.tfar;
  hit.triangle = static_cast<int>(rh.hit.primID);
  Vector n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  if (n.squaredNorm() > 0) n.normalize();
  if (n.dot(direction) > 0) n = -n;
  hit.normal = n;
  return hit;
}

std::optional<double> RayCaster::heightAt(double x, double y) const {
  const double top = bounds_.max.z() + 1.0;
  // A vertical ray exactly on a shared edge can slip between the two triangles (measured: 256
  // misses in 14,400 grid-aligned casts on the MET mesh, 8 in 2,400 off-grid), which would drop a
  // rover wheel through the world; a few micrometres aside it hits.
  static constexpr double kNudge[4][2] = {{0, 0}, {1e-6, 2e-6}, {-2e-6, 1e-6}, {1.5e-6, -1.5e-6}};
  for (const auto& d : kNudge) {
    const auto hit = cast(Point(x + d[0], y + d[1], top), -Vector::UnitZ(), top - bounds_.min.z() + 2.0);
    if (hit) return top - hit->distance;
  }
  return std::nullopt;
}

}  // namespace itmnav::spatial
