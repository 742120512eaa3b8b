// Re-localization from scans (issue 18): each new scan is registered (point-to-plane ICP) against
// the previous one, odometry's relative pose as the initial guess and prior. A match that is
// degenerate, covers too little, or disagrees with odometry beyond their joint covariance is
// rejected (odometry stands); an accepted one becomes an `icp` relation in the map store, and the
// pose the store then derives (odometry and ICP fused along the chain) corrects the pose source.
#pragma once

#include <optional>
#include <string>

#include "itmnav/core/se3.h"
#include "itmnav/core/types.h"
#include "itmnav/registration/icp.h"

namespace itmnav::navigation {

struct ScanLocalizerOptions {
  registration::IcpOptions icp;
  double voxel_m = 0.1;           ///< both clouds thinned to one point per voxel
  /// The scan thinned to one point per voxel of this size for the match against the global
  /// map (matchGlobal). A 1 m DEM holds no detail a 10 cm voxel would add, and 10 cm voxels
  /// keep the scan's dense rings around the mast, which hold height, roll and pitch but not
  /// x, y and yaw: on MET every match was refused as degenerate, at 100 ms a scan. With 0.4 m
  /// the distant relief weighs as much as the near ground (README, "Scan matching").
  double global_voxel_m = 0.4;
  double min_fitness = 0.3;       ///< share of the new scan's points matched
  /// Squared Mahalanobis distance between ICP's and odometry's relative poses, under the sum of
  /// their covariances, above which ICP is rejected (chi-square, 6 degrees of freedom, 0.999).
  double max_disagreement = 22.46;
  /// After an accepted match, the run of maps linked by matches is turned about its first map to
  /// agree with the attitude every one of them read at rest (gravity, compass): the chain alone
  /// keeps the first map's heading error, a lateral error growing with the distance
  /// (navigation/attitude_anchor.h).
  bool fuse_attitude = true;
  ScanLocalizerOptions();
};

/// What registering one scan gave.
struct ScanMatch {
  bool tried = false, accepted = false;
  std::string verdict;            ///< "accepted", or why not
  registration::IcpResult icp;
  double disagreement = 0;        ///< the squared Mahalanobis distance to odometry
  double ms = 0;                  ///< normals, trees and ICP
  PoseWithCovariance relative;    ///< the previous scan's sensor frame -> this one's (ICP), when accepted
};

class ScanLocalizer {
 public:
  explicit ScanLocalizer(ScanLocalizerOptions options = {}) : o_(std::move(options)) {}
  /// Registers `points` (sensor frame) taken at `sensor_estimate` (odometry's) against the
  /// previous scan, then keeps them as the next scan's target. The first scan has none.
  ScanMatch match(const std::vector<Point>& points, const PoseWithCovariance& sensor_estimate);
  /// The previous scan's sensor estimate after a correction (the next guess starts from it).
  void corrected(const PoseWithCovariance& sensor_estimate) { previous_estimate_ = sensor_estimate; }

  /// The global map (a mesh in the world frame, such as the 1 m DEM's) that matchGlobal
  /// registers against, point to triangle.
  void setGlobalMap(TriangleMesh world_mesh) { global_ = std::move(world_mesh); }
  bool hasGlobalMap() const { return global_.has_value(); }
  /// Registers `points` (sensor frame) against the global map from `sensor_estimate` (the
  /// sensor in the world), accepted by the same rules as a scan match, the estimate's own
  /// covariance standing for odometry's. `relative` is then the sensor's pose in the world.
  ScanMatch matchGlobal(const std::vector<Point>& points, const PoseWithCovariance& sensor_estimate) const;

 private:
  /// Accepts or rejects a match against a guess with the guess's covariance.
  void judge(ScanMatch& m, const PoseWithCovariance& guess) const;
  ScanLocalizerOptions o_;
  std::optional<TriangleMesh> global_;
  std::optional<registration::OrientedCloud> previous_;
  PoseWithCovariance previous_estimate_;
};

}  // namespace itmnav::navigation
