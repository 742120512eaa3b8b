// Following a local path (paper §7): Astolfi's discontinuous state-feedback law in polar
// coordinates (rho, alpha, beta) towards a target pose that slides along the Catmull-Rom
// spline; more speed when the IMU says uphill; tuned to prefer forward motion over turning
// (it turns on the spot rather than reverse when the target is far off the nose).
#pragma once

#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::navigation {

struct ControllerOptions {
  double k_rho = 0.6, k_alpha = 1.6, k_beta = -0.3;  ///< k_rho > 0, k_beta < 0, k_alpha > k_rho
  double max_speed = 0.35;          ///< m/s on level ground
  double uphill_boost = 1.3;        ///< speed factor when climbing
  double uphill_deg = 5;            ///< nose-up pitch that counts as climbing
  double max_turn_rate = 0.8;       ///< rad/s
  double lookahead_m = 0.6;         ///< target this far along the spline
  double turn_in_place_deg = 60;    ///< target further off the nose than this: stop and turn
  double goal_tolerance_m = 0.15;   ///< done within this of the path's end
};

struct ControlCommand {
  double v = 0, omega = 0;
  bool done = false;
};

/// Astolfi's law for a goal pose (x, y, heading) from the current planar pose. With
/// `allow_reverse`, a goal behind the rover is approached backwards (the discontinuity).
ControlCommand astolfi(const Eigen::Vector3d& pose, const Eigen::Vector3d& goal, const ControllerOptions& options,
                       bool allow_reverse = true);

class PathFollower {
 public:
  PathFollower(std::vector<Point> path, const ControllerOptions& options = {});
  /// One control step from the estimated pose and its pitch (nose-up positive, radians).
  ControlCommand update(const Pose& estimate);
  std::size_t targetIndex() const { return index_; }

 private:
  std::vector<Point> path_;
  ControllerOptions options_;
  std::size_t index_ = 0;  ///< nearest path point reached so far (never goes back)
};

}  // namespace itmnav::navigation
