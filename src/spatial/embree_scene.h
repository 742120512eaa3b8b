// Internal: one Embree device + scene over a triangle mesh, shared by the ray caster (sim) and
// the mesh distance queries (terrain).
#pragma once

#include <embree3/rtcore.h>

#include "embree_runtime.h"

#include "itmnav/core/types.h"

namespace itmnav::detail {

class EmbreeScene {
 public:
  /// Throws InvalidArgument on an empty mesh or an out-of-range index, Error if Embree fails.
  explicit EmbreeScene(const TriangleMesh& mesh);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  RTCScene scene() const { return scene_; }
  /// Embree's functions (loaded by the first scene built).
  const EmbreeApi& api() const { return *api_; }

 private:
  const EmbreeApi* api_ = nullptr;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace itmnav::detail
