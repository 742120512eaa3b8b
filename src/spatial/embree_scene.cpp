#include "embree_scene.h"

#include <cmath>
#include <string>

#include "itmnav/core/errors.h"

namespace itmnav::detail {

EmbreeScene::EmbreeScene(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw InvalidArgument("Embree scene: the mesh has no triangles");
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const int idx = mesh.triangles[i][c];
      if (idx < 0 || static_cast<std::size_t>(idx) >= mesh.vertices.size()) {
        throw InvalidArgument("Embree scene: triangle " + std::to_string(i) + " has vertex index " + std::to_string(idx) + " out of range");
      }
    }
  }
  // Embree works in single precision and asserts on non-finite geometry: refuse it here.
  constexpr double kFloatLimit = 1e30;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Point& p = mesh.vertices[i];
    if (!(std::abs(p.x()) < kFloatLimit && std::abs(p.y()) < kFloatLimit && std::abs(p.z()) < kFloatLimit)) {
      throw InvalidArgument("Embree scene: vertex " + std::to_string(i) + " is not a finite point within 1e30 m");
    }
  }
  api_ = &embree();
  const EmbreeApi& api = *api_;
  device_ = api.rtcNewDevice(nullptr);
  if (!device_) throw Error("Embree: cannot create a device (error " + std::to_string(api.rtcGetDeviceError(nullptr)) + ")");
  scene_ = api.rtcNewScene(device_);
  api.rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = api.rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(api.rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int c = 0; c < 3; ++c) v[3 * i + c] = static_cast<float>(mesh.vertices[i][c]);
  }
  auto* t = static_cast<unsigned*>(api.rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c) t[3 * i + c] = static_cast<unsigned>(mesh.triangles[i][c]);
  }
  api.rtcSetGeometryMask(geom, 0xFFFFFFFFu);
  api.rtcCommitGeometry(geom);
  api.rtcAttachGeometry(scene_, geom);
  api.rtcReleaseGeometry(geom);
  api.rtcCommitScene(scene_);
}

EmbreeScene::~EmbreeScene() {
  if (scene_) api_->rtcReleaseScene(scene_);
  if (device_) api_->rtcReleaseDevice(device_);
}

}  // namespace itmnav::detail
