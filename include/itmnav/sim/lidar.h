// LIDAR simulator: rays cast with Embree against the true surface; shadows behind rocks come
// from the geometry. Sensor frame: x forward, y left, z up.
#pragma once

#include <cstdint>
#include <string>

#include "itmnav/core/types.h"
#include "itmnav/spatial/ray_caster.h"

namespace itmnav::sim {

/// A scanning pattern: rows of constant elevation (row 0 on top), columns of constant azimuth.
struct LidarOptions {
  std::string sensor = "sick360";
  double azimuth_min_deg = 0;        ///< first column's azimuth, sensor frame
  double azimuth_fov_deg = 360;      ///< columns span [min, min + fov) (full turn) or [min, min + fov]
  double azimuth_step_deg = 0.5;
  double elevation_min_deg = -90;
  double elevation_max_deg = 90;
  double elevation_step_deg = 0.33;
  double min_range_m = 1.0;          ///< closer returns are the rover itself: dropped
  double max_range_m = 30.0;
  double range_noise_m = 0.01;       ///< Gaussian sigma
  double mast_height_m = 0.8;        ///< sensor above the ground under it
  std::uint64_t seed = 1;            ///< noise seed
};

/// The paper's sensors: "sick360" (SICK LMS on a rotary table: 180 deg vertical, 360 deg pan,
/// 30 m) and "ilris3d" (Optech ILRIS 3D: 40 deg x 40 deg, long range). Throws InvalidArgument.
LidarOptions sensorPreset(const std::string& name);

/// Casts one ray per (row, col); misses and out-of-range returns are no-returns. The scan's
/// pose is `sensor_pose`; samples are in the sensor frame. Deterministic for a given seed.
PolarScan simulateScan(const spatial::RayCaster& world, const Pose& sensor_pose, const LidarOptions& options);

/// The sensor pose of a levelled sensor `mast_height_m` above the surface at (x, y), heading
/// `yaw`. Throws InvalidArgument when (x, y) has no surface under it.
Pose sensorPoseAt(const spatial::RayCaster& world, double x, double y, double yaw, double mast_height_m);

}  // namespace itmnav::sim
