#include "itmnav/navigation/attitude_anchor.h"

#include <Eigen/LU>

namespace itmnav::navigation {

void AttitudeAnchor::startRun(int id, const Eigen::Matrix3d& measured, const Eigen::Matrix3d& covariance) {
  readings_.clear();
  readings_.push_back({id, measured, covariance});
}

void AttitudeAnchor::extendRun(int id, const Eigen::Matrix3d& measured, const Eigen::Matrix3d& covariance) {
  if (readings_.empty()) return startRun(id, measured, covariance);
  readings_.push_back({id, measured, covariance});
}

void AttitudeAnchor::anchor(MapStore& maps) const {
  if (readings_.empty()) return;
  // A turn d of the first map (its frame) turns map j by R_0j^T d (its frame): each reading
  // says R_0j^T d = log(R_j^T M_j) with the reading's covariance. Summed information.
  const Eigen::Matrix3d r0 = maps.estimate(readings_.front().id).pose.linear();
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  Vector rhs = Vector::Zero();
  for (const Reading& r : readings_) {
    const Eigen::Matrix3d rj = maps.estimate(r.id).pose.linear();
    const Eigen::Matrix3d r0j = r0.transpose() * rj;
    const Vector innovation = so3Log(rj.transpose() * r.measured);
    const Eigen::Matrix3d a = (r0j * r.covariance * r0j.transpose()).inverse();
    info += a;
    rhs += a * (r0j * innovation);
  }
  const Eigen::Matrix3d cov = info.inverse();
  maps.turnAtItsOrigin(readings_.front().id, cov * rhs, cov);
}

}  // namespace itmnav::navigation
