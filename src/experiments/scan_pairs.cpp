#include "scan_pairs.h"

#include <cmath>

#include "itmnav/core/geometry.h"

namespace itmnav::experiments {
namespace {

std::vector<Point> sensorPoints(const PolarScan& scan) {
  std::vector<Point> p;
  p.reserve(scan.samples.size());
  for (const auto& s : scan.samples) p.push_back(polarToCartesian(s));
  return p;
}

}  // namespace

ScanPair simulateScanPair(const sim::World& world, const spatial::RayCaster& caster, sim::Rng& rng, double baseline_m,
                          sim::LidarOptions lidar, std::size_t min_returns) {
  ScanPair p;
  for (int attempt = 0; attempt < 50 && (p.a.samples.size() < min_returns || p.b.samples.size() < min_returns); ++attempt) {
    const double x = rng.uniform(3, world.width_m - 3), y = rng.uniform(3, world.depth_m - 3), yaw = rng.uniform(0, 2 * M_PI);
    const double xb = x + baseline_m * std::cos(yaw), yb = y + baseline_m * std::sin(yaw);
    if (xb < 1 || yb < 1 || xb > world.width_m - 1 || yb > world.depth_m - 1 || !caster.heightAt(x, y) || !caster.heightAt(xb, yb)) continue;
    p.pa = sim::sensorPoseAt(caster, x, y, yaw, lidar.mast_height_m);
    p.pb = sim::sensorPoseAt(caster, xb, yb, yaw + rng.uniform(-0.3, 0.3), lidar.mast_height_m);
    lidar.seed = rng.next();
    p.a = sim::simulateScan(caster, p.pa, lidar);
    lidar.seed = rng.next();
    p.b = sim::simulateScan(caster, p.pb, lidar);
  }
  p.scanned = p.a.samples.size() >= min_returns && p.b.samples.size() >= min_returns;
  return p;
}

Pose perturbedGuess(const Pose& truth, sim::Rng& rng, double sigma_m, double sigma_deg) {
  Tangent6 off;
  const double sr = sigma_deg * kDegree;
  off << sigma_m * rng.normal(), sigma_m * rng.normal(), sigma_m / 3 * rng.normal(), sr / 3 * rng.normal(), sr / 3 * rng.normal(),
      sr * rng.normal();
  return truth * se3Exp(off);
}

registration::IcpResult registerPair(const PolarScan& a, const PolarScan& b, const Pose& initial,
                                     const navigation::ScanLocalizerOptions& localizer) {
  const registration::OrientedCloud target =
      registration::withNormals(registration::voxelDownsample(sensorPoints(a), localizer.voxel_m), Point::Zero());
  return registration::pointToPlaneIcp(registration::voxelDownsample(sensorPoints(b), localizer.voxel_m), target, initial, localizer.icp);
}

}  // namespace itmnav::experiments
