#include "itmnav/navigation/path_follower.h"

#include <algorithm>
#include <cmath>

#include "itmnav/core/geometry.h"

namespace itmnav::navigation {

ControlCommand astolfi(const Eigen::Vector3d& pose, const Eigen::Vector3d& goal, const ControllerOptions& o, bool allow_reverse) {
  ControlCommand c;
  const double dx = goal.x() - pose.x(), dy = goal.y() - pose.y();
  const double rho = std::hypot(dx, dy);
  double alpha = wrapPi(std::atan2(dy, dx) - pose.z());
  double direction = 1;
  if (allow_reverse && std::abs(alpha) > M_PI / 2) {  // the goal is behind: drive backwards
    direction = -1;
    alpha = wrapPi(alpha + M_PI);
  }
  const double beta = wrapPi(goal.z() - pose.z() - alpha);
  c.v = direction * o.k_rho * rho;
  c.omega = o.k_alpha * alpha + o.k_beta * beta;
  return c;
}

PathFollower::PathFollower(std::vector<Point> path, const ControllerOptions& options) : path_(std::move(path)), options_(options) {}

ControlCommand PathFollower::update(const Pose& est) {
  ControlCommand c;
  if (path_.empty()) {
    c.done = true;
    return c;
  }
  const Point p = est.translation();
  const Eigen::Matrix3d& r = est.linear();
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  const double pitch_up = std::atan2(r(2, 0), std::hypot(r(0, 0), r(1, 0)));  // nose-up positive
  auto dist = [&](std::size_t k) { return std::hypot(path_[k].x() - p.x(), path_[k].y() - p.y()); };
  // Advance to the nearest point within the next few metres of path.
  std::size_t best = index_;
  double along = 0;
  for (std::size_t k = index_ + 1; k < path_.size() && along < 3.0; ++k) {
    along += (path_[k] - path_[k - 1]).head<2>().norm();
    if (dist(k) < dist(best)) best = k;
  }
  index_ = best;
  const std::size_t last = path_.size() - 1;
  double remaining = 0;  // along the path from the nearest point (closed loops start at their end)
  for (std::size_t k = index_; k < last && remaining <= options_.lookahead_m; ++k) remaining += (path_[k + 1] - path_[k]).head<2>().norm();
  if (dist(last) <= options_.goal_tolerance_m && remaining <= options_.lookahead_m) {
    c.done = true;
    return c;
  }
  // The target: lookahead metres further along, heading along the path there.
  std::size_t t = index_;
  along = 0;
  while (t < last && along < options_.lookahead_m) {
    along += (path_[t + 1] - path_[t]).head<2>().norm();
    ++t;
  }
  const std::size_t a = t > 0 ? t - 1 : 0, b = std::max<std::size_t>(t, 1);
  const double heading = path_.size() > 1 ? std::atan2(path_[b].y() - path_[a].y(), path_[b].x() - path_[a].x()) : yaw;
  c = astolfi({p.x(), p.y(), yaw}, {path_[t].x(), path_[t].y(), heading}, options_, false);
  const double alpha = wrapPi(std::atan2(path_[t].y() - p.y(), path_[t].x() - p.x()) - yaw);
  // Forward motion preferred: far off the nose, turn on the spot; near the end, slow down.
  const double limit = options_.max_speed * (pitch_up > options_.uphill_deg * M_PI / 180 ? options_.uphill_boost : 1.0);
  c.v = std::abs(alpha) > options_.turn_in_place_deg * M_PI / 180 ? 0.0 : std::clamp(c.v, 0.0, limit) * std::cos(alpha);
  if (t == last) c.v = std::min(c.v, std::max(0.05, options_.k_rho * dist(last)));
  c.omega = std::clamp(c.omega, -options_.max_turn_rate, options_.max_turn_rate);
  return c;
}

}  // namespace itmnav::navigation
