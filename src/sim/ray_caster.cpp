#include "itmnav/sim/ray_caster.h"

#include <embree3/rtcore.h>

#include <limits>
#include <string>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"

namespace itmnav::sim {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCaster::RayCaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.triangles.empty()) throw InvalidArgument("RayCaster: the mesh has no triangles");
  bounds_ = meshBounds(mesh);
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) v[3 * i + c] = static_cast<float>(mesh.vertices[i][c]);
  }
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const int idx = mesh.triangles[i][c];
      if (idx < 0 || static_cast<std::size_t>(idx) >= mesh.vertices.size()) {
        rtcReleaseGeometry(geom);
        throw InvalidArgument("RayCaster: triangle " + std::to_string(i) + " has vertex index " + std::to_string(idx) + " out of range");
      }
      t[3 * i + c] = static_cast<unsigned>(idx);
    }
  }
  rtcSetGeometryMask(geom, 0xFFFFFFFFu);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
}

RayCaster::~RayCaster() = default;

std::optional<RayHit> RayCaster::cast(const Point& origin, const Vector& direction, double t_max,
                                      double t_min) const {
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
  rtcIntersect1(impl_->scene, &context, &rh);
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
  const auto hit = cast(Point(x, y, top), -Vector::UnitZ(), top - bounds_.min.z() + 2.0);
  if (!hit) return std::nullopt;
  return top - hit->distance;
}

}  // namespace itmnav::sim
