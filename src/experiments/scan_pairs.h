// Internal to the experiments: two sick360 scans of one world a given distance apart, the
// second heading on from the first, and an odometry-like guess of how they lie.
#pragma once

#include "itmnav/core/se3.h"
#include "itmnav/navigation/scan_localizer.h"
#include "itmnav/registration/icp.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/random.h"
#include "itmnav/sim/terrain.h"
#include "itmnav/spatial/ray_caster.h"

namespace itmnav::experiments {

struct ScanPair {
  PolarScan a, b;
  Pose pa = Pose::Identity(), pb = Pose::Identity();  ///< the sensors' true poses in the world
  bool scanned = false;                              ///< both scans have enough returns
  Pose truth() const { return pa.inverse() * pb; }    ///< b's frame -> a's
};

/// Up to 50 tries at random places on the terrain until both scans have `min_returns` returns.
ScanPair simulateScanPair(const sim::World& world, const spatial::RayCaster& caster, sim::Rng& rng, double baseline_m,
                          sim::LidarOptions lidar, std::size_t min_returns = 2000);

/// The truth off by a random error: x, y with sigma `sigma_m` (z a third), yaw with sigma
/// `sigma_deg` (roll, pitch a third), applied on the right.
Pose perturbedGuess(const Pose& truth, sim::Rng& rng, double sigma_m, double sigma_deg);

/// b registered onto a from `initial` as the mission's localizer does (voxels, point to plane).
registration::IcpResult registerPair(const PolarScan& a, const PolarScan& b, const Pose& initial,
                                     const navigation::ScanLocalizerOptions& localizer);

}  // namespace itmnav::experiments
