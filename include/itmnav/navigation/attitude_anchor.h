// The heading a chain of scan matches carries. Matches measure each map's rotation relative to
// the previous one to a few thousandths of a degree, so along a run of accepted matches every
// map keeps the attitude error of the run's first map (its compass reading at rest: 0.5 degree),
// and the position error grows with the distance driven. Each map of the run was also levelled
// and read its compass at rest, independently. AttitudeAnchor keeps those readings and gives
// the turn of the run's first map (about its own origin) that fits the whole run to all of them
// in the least-squares sense; the map store applies it (MapStore::turnAtItsOrigin) and every map
// of the run turns with the first.
#pragma once

#include <vector>

#include "itmnav/core/se3.h"
#include "itmnav/navigation/map_store.h"

namespace itmnav::navigation {

class AttitudeAnchor {
 public:
  /// Map `id` starts a run (the first map, or one whose match was not accepted): `measured` is
  /// the sensor's attitude read at rest, `covariance` its uncertainty (its own frame).
  void startRun(int id, const Eigen::Matrix3d& measured, const Eigen::Matrix3d& covariance);
  /// Map `id` joined the run through an accepted match.
  void extendRun(int id, const Eigen::Matrix3d& measured, const Eigen::Matrix3d& covariance);
  /// Turns the run's first map in `maps` so the run agrees with every reading (one
  /// Gauss-Newton step; the readings' information summed). Does nothing without a run.
  void anchor(MapStore& maps) const;
  int runStart() const { return readings_.empty() ? -1 : readings_.front().id; }
  std::size_t runLength() const { return readings_.size(); }

 private:
  struct Reading {
    int id;
    Eigen::Matrix3d measured, covariance;
  };
  std::vector<Reading> readings_;
};

}  // namespace itmnav::navigation
