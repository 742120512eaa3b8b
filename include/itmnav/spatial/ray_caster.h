// Ray casting against a triangle mesh (Embree 3). Thread-safe queries after construction.
#pragma once

#include <memory>
#include <optional>

#include "itmnav/core/types.h"

namespace itmnav::spatial {

struct RayHit {
  double distance = 0;    ///< metres along the (unit) direction
  int triangle = -1;      ///< index into the mesh's triangles
  Vector normal = Vector::UnitZ();  ///< unit geometric normal, facing the ray origin
};

class RayCaster {
 public:
  /// Builds the acceleration structure over `mesh` (copied into Embree's buffers).
  explicit RayCaster(const TriangleMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// First hit along `origin + t * direction`, t in [t_min, t_max]; `direction` must be unit.
  std::optional<RayHit> cast(const Point& origin, const Vector& direction, double t_max,
                             double t_min = 0.0) const;
  /// Highest surface point below (x, y) (vertical ray from above the mesh), if any.
  std::optional<double> heightAt(double x, double y) const;
  const Bounds& bounds() const { return bounds_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Bounds bounds_;
};

}  // namespace itmnav::spatial
