#include "itmnav/navigation/scan_localizer.h"

#include <Eigen/Cholesky>

#include <chrono>

namespace itmnav::navigation {

ScanLocalizerOptions::ScanLocalizerOptions() {
  icp.max_distance_m = 0.5;
  icp.max_iterations = 30;
  // Gently rolling ground leaves x, y and yaw weakly held (condition numbers of 1,000 - 5,000
  // on MET between scans 5 m apart): accepted, their covariance says how weakly, and the fusion
  // with odometry weighs them by it. Past 1e4 the match is refused.
  icp.max_condition = 1e4;
}

ScanMatch ScanLocalizer::match(const std::vector<Point>& points, const PoseWithCovariance& sensor_estimate) {
  const auto t0 = std::chrono::steady_clock::now();
  ScanMatch m;
  std::vector<Point> thinned = registration::voxelDownsample(points, o_.voxel_m);
  if (previous_) {
    m.tried = true;
    // Odometry's guess of this scan's frame in the previous one. Its uncertainty counts both
    // estimates' covariances whole: at rest odometry re-levels and re-reads the compass, so its
    // heading's error is not a sum of increments, and the increment's covariance would
    // understate what it can be off by.
    const PoseWithCovariance odometry = between(previous_estimate_, sensor_estimate);
    m.icp = registration::pointToPlaneIcp(thinned, *previous_, odometry.pose, o_.icp);
    judge(m, odometry);
  }
  previous_ = registration::withNormals(std::move(thinned), Point::Zero());
  previous_estimate_ = sensor_estimate;
  m.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

ScanMatch ScanLocalizer::matchGlobal(const std::vector<Point>& points, const PoseWithCovariance& sensor_estimate) const {
  const auto t0 = std::chrono::steady_clock::now();
  ScanMatch m;
  if (!global_) return m;
  m.tried = true;
  m.icp = registration::pointToTriangleIcp(registration::voxelDownsample(points, o_.global_voxel_m), *global_, sensor_estimate.pose, o_.icp);
  judge(m, sensor_estimate);
  m.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

void ScanLocalizer::judge(ScanMatch& m, const PoseWithCovariance& guess) const {
  const Tangent6 e = se3Log(guess.pose.inverse() * m.icp.transform);
  const Eigen::LDLT<Matrix6> joint(guess.covariance + m.icp.covariance);
  m.disagreement = e.dot(joint.solve(e));
  if (m.icp.degenerate) {
    m.verdict = "rejected: degenerate (condition number " + std::to_string(m.icp.condition_number) + ")";
  } else if (m.icp.fitness < o_.min_fitness) {
    m.verdict = "rejected: fitness " + std::to_string(m.icp.fitness) + " below " + std::to_string(o_.min_fitness);
  } else if (!(m.disagreement <= o_.max_disagreement)) {
    m.verdict = "rejected: disagrees with odometry (squared Mahalanobis distance " + std::to_string(m.disagreement) + ")";
  } else {
    m.accepted = true;
    m.verdict = "accepted";
    m.relative = {m.icp.transform, m.icp.covariance};
  }
}

}  // namespace itmnav::navigation
