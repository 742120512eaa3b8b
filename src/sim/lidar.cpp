#include "itmnav/sim/lidar.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"
#include "itmnav/sim/random.h"

namespace itmnav::sim {
namespace {

int steps(double span, double step) { return static_cast<int>(std::floor(span / step + 1e-9)); }

void validate(const LidarOptions& o) {
  for (const auto& [name, v] : {std::pair<const char*, double>{"azimuth_min_deg", o.azimuth_min_deg}, {"azimuth_fov_deg", o.azimuth_fov_deg},
                                {"azimuth_step_deg", o.azimuth_step_deg}, {"elevation_min_deg", o.elevation_min_deg},
                                {"elevation_max_deg", o.elevation_max_deg}, {"elevation_step_deg", o.elevation_step_deg},
                                {"min_range_m", o.min_range_m}, {"max_range_m", o.max_range_m}, {"range_noise_m", o.range_noise_m},
                                {"mast_height_m", o.mast_height_m}}) {
    if (!std::isfinite(v)) throw InvalidArgument(std::string("lidar.") + name + " must be a finite number");
  }
  if (!(o.mast_height_m >= 0 && o.mast_height_m <= 100)) {
    throw InvalidArgument("lidar.mast_height_m must be in [0, 100] m, got " + std::to_string(o.mast_height_m));
  }
  if (!(o.azimuth_step_deg > 0 && o.elevation_step_deg > 0)) throw InvalidArgument("lidar: angular steps must be > 0");
  if (!(o.azimuth_fov_deg > 0 && o.azimuth_fov_deg <= 360)) throw InvalidArgument("lidar.azimuth_fov_deg must be in (0, 360]");
  if (!(o.elevation_min_deg >= -90 && o.elevation_max_deg <= 90 && o.elevation_min_deg < o.elevation_max_deg))
    throw InvalidArgument("lidar: need -90 <= elevation_min_deg < elevation_max_deg <= 90");
  if (!(o.min_range_m >= 0 && o.max_range_m > o.min_range_m)) throw InvalidArgument("lidar: need 0 <= min_range_m < max_range_m");
  if (!(o.range_noise_m >= 0)) throw InvalidArgument("lidar.range_noise_m must be >= 0");
  if (steps(o.azimuth_fov_deg, o.azimuth_step_deg) * static_cast<double>(steps(o.elevation_max_deg - o.elevation_min_deg, o.elevation_step_deg)) > 5e7)
    throw InvalidArgument("lidar: more than 50 million rays per scan; increase the angular steps");
}
}  // namespace

LidarOptions sensorPreset(const std::string& name) {
  LidarOptions o;
  o.sensor = name;
  if (name == "sick360") return o;  // the defaults are the SICK-on-a-rotary-table sensor
  if (name == "ilris3d") {
    o.azimuth_min_deg = -20;
    o.azimuth_fov_deg = 40;
    o.azimuth_step_deg = 0.14;
    o.elevation_min_deg = -30;
    o.elevation_max_deg = 10;
    o.elevation_step_deg = 0.14;
    o.min_range_m = 3.0;
    o.max_range_m = 800.0;
    o.range_noise_m = 0.007;
    return o;
  }
  throw InvalidArgument("unknown sensor '" + name + "': expected sick360 or ilris3d");
}

Pose sensorPoseAt(const spatial::RayCaster& world, double x, double y, double yaw, double mast_height_m) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw)) {
    throw InvalidArgument("sensor pose: the position and heading must be finite numbers");
  }
  if (!(mast_height_m >= 0 && mast_height_m <= 100)) {
    throw InvalidArgument("lidar.mast_height_m must be in [0, 100] m, got " + std::to_string(mast_height_m));
  }
  const auto ground = world.heightAt(x, y);
  if (!ground) {
    throw InvalidArgument("no terrain under (" + std::to_string(x) + ", " + std::to_string(y) + "): the position is outside the world");
  }
  return makePose(Point(x, y, *ground + mast_height_m), yaw);
}

PolarScan simulateScan(const spatial::RayCaster& world, const Pose& sensor_pose, const LidarOptions& o) {
  validate(o);
  const bool full_turn = o.azimuth_fov_deg >= 360 - 1e-9;
  const int cols = steps(o.azimuth_fov_deg, o.azimuth_step_deg) + (full_turn ? 0 : 1);
  const int rows = steps(o.elevation_max_deg - o.elevation_min_deg, o.elevation_step_deg) + 1;
  std::vector<PolarSample> grid(static_cast<std::size_t>(rows) * cols);
  std::vector<char> valid(grid.size(), 0);
  const Point origin = sensor_pose.translation();
  const Eigen::Matrix3d rot = sensor_pose.rotation();
  tbb::parallel_for(0, rows, [&](int r) {
    const double el = (o.elevation_max_deg - r * o.elevation_step_deg) * kDegree;
    for (int c = 0; c < cols; ++c) {
      const double az = wrapTwoPi((o.azimuth_min_deg + c * o.azimuth_step_deg) * kDegree);
      const Vector dir = rot * polarDirection(az, el);
      const auto hit = world.cast(origin, dir, o.max_range_m);
      if (!hit) continue;
      const std::uint64_t key = hashCombine(o.seed, static_cast<std::uint64_t>(r) * cols + c);
      const double range = hit->distance + o.range_noise_m * hashedNormal(key);
      if (range < o.min_range_m || range > o.max_range_m) continue;
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      // Intensity: a Lambertian-like return strength from the incidence angle.
      const float intensity = static_cast<float>(std::abs(hit->normal.dot(dir)));
      grid[i] = PolarSample{az, el, range, intensity, r, c};
      valid[i] = 1;
    }
  });
  PolarScan scan;
  scan.sensor = o.sensor;
  scan.sensor_pose = sensor_pose;
  scan.rows = rows;
  scan.cols = cols;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (valid[i]) scan.samples.push_back(grid[i]);
  }
  return scan;
}

}  // namespace itmnav::sim
