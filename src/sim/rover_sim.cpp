#include "itmnav/sim/rover_sim.h"

#include <algorithm>
#include <cmath>

#include "itmnav/core/errors.h"
#include "itmnav/core/geometry.h"

namespace itmnav::sim {
namespace {

constexpr double kGravity = 9.80665;

/// Distance from point (px, py) to the axis-aligned rectangle [-hx, hx] x [-hy, hy].
double rectDistance(double px, double py, double hx, double hy) {
  const double dx = std::max(0.0, std::abs(px) - hx), dy = std::max(0.0, std::abs(py) - hy);
  return std::hypot(dx, dy);
}

}  // namespace

SimulatedRover::SimulatedRover(const World& world, const spatial::RayCaster& caster, const LidarOptions& lidar, double x, double y,
                               double yaw, const RoverSimOptions& options)
    : world_(world), caster_(caster), lidar_(lidar), options_(options), rng_(hashCombine(options.seed, 0xB0B)) {
  if (!options.noise_free) {
    for (int k = 0; k < 3; ++k) {
      gyro_bias_[k] = options.gyro_bias_rad_s * rng_.normal();
      accel_bias_[k] = options.accel_bias_m_s2 * rng_.normal();
    }
  }
  settle(x, y, yaw);
  if (halted_) throw InvalidArgument("rover start (" + std::to_string(x) + ", " + std::to_string(y) + ") " + *halted_);
  track_.push_back(pose_.translation());
  rest(options.rest_settle_s);
}

void SimulatedRover::settle(double x, double y, double yaw) {
  const double hx = 0.5 * options_.length_m, hy = 0.5 * options_.width_m;
  const double c = std::cos(yaw), s = std::sin(yaw);
  double h[4];  // front-left, front-right, rear-left, rear-right
  const double corners[4][2] = {{hx, hy}, {hx, -hy}, {-hx, hy}, {-hx, -hy}};
  for (int k = 0; k < 4; ++k) {
    const auto z = caster_.heightAt(x + c * corners[k][0] - s * corners[k][1], y + s * corners[k][0] + c * corners[k][1]);
    if (!z) {
      halted_ = "left the world (no terrain under a wheel)";
      return;
    }
    h[k] = *z;
  }
  const double front = 0.5 * (h[0] + h[1]), rear = 0.5 * (h[2] + h[3]);
  const double left = 0.5 * (h[0] + h[2]), right = 0.5 * (h[1] + h[3]);
  const double pitch = -std::atan2(front - rear, options_.length_m);  // nose up is negative about +y
  const double roll = std::atan2(left - right, options_.width_m);
  yaw_ = yaw;
  pose_ = makePose(Point(x, y, 0.25 * (h[0] + h[1] + h[2] + h[3])), yaw, pitch, roll);
}

Pose SimulatedRover::sensorMount() const {
  Pose m = Pose::Identity();
  m.translation() = Point(0, 0, lidar_.mast_height_m);
  return m;
}

PolarScan SimulatedRover::scan() {
  LidarOptions o = lidar_;
  o.seed = hashCombine(options_.seed, 0x5CA9 + static_cast<std::uint64_t>(scans_++));
  PolarScan s = simulateScan(caster_, pose_ * sensorMount(), o);
  s.sensor_pose = Pose::Identity();  // the rover does not know where it is
  return s;
}

void SimulatedRover::drive(double v, double omega, double dt_s) {
  if (halted_ || dt_s <= 0) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(dt_s / 0.05)));
  for (int k = 0; k < steps && !halted_; ++k) step(v, omega, dt_s / steps);
}

void SimulatedRover::step(double v_cmd, double w_cmd, double dt) {
  const double noise = options_.noise_free ? 0.0 : 1.0;
  const double v = std::clamp(v_cmd, -options_.max_speed, options_.max_speed);
  const double w = std::clamp(w_cmd, -options_.max_turn_rate, options_.max_turn_rate);
  const Eigen::Matrix3d r0 = pose_.linear();
  const Point p0 = pose_.translation();
  const Vector v0 = last_velocity_;
  // Nose-up angle of the body: slopes slip more, and too steep a climb goes nowhere.
  const Vector forward = r0.col(0);
  const double climb = std::atan2(forward.z(), forward.head<2>().norm()) * (v >= 0 ? 1 : -1);
  double slip = options_.slip_straight + options_.slip_per_slope * std::max(0.0, climb) + noise * options_.slip_noise * rng_.normal();
  if (options_.noise_free) slip = 0;
  if (climb > options_.max_climb_deg * kDegree) slip = 1;
  slip = std::clamp(slip, 0.0, 1.0);
  const double turn_loss = options_.noise_free ? 0.0 : std::clamp(options_.slip_turn + options_.slip_noise * rng_.normal(), 0.0, 0.9);
  const double v_true = v * (1 - slip), w_true = w * (1 - turn_loss);
  const double yaw = yaw_ + w_true * dt;
  const double mid = yaw_ + 0.5 * w_true * dt;
  const double horizontal = v_true * dt * std::cos(climb);
  settle(p0.x() + horizontal * std::cos(mid), p0.y() + horizontal * std::sin(mid), yaw);
  if (halted_) return;
  // Encoders see the wheels turn, slip or not; the skid-steer turn shows up as a speed difference.
  left_wheel_m_ += (v - w * 0.5 * options_.track_m) * dt;
  right_wheel_m_ += (v + w * 0.5 * options_.track_m) * dt;
  const double q = options_.encoder_counts_per_m;  // whole encoder counts
  reading_.left_m = std::floor(left_wheel_m_ * q) / q;
  reading_.right_m = std::floor(right_wheel_m_ * q) / q;
  // Gyro: body rates from the attitude change; accelerometer: specific force in the body frame.
  const Eigen::Matrix3d dr = r0.transpose() * pose_.linear();
  const Eigen::AngleAxisd aa(dr);
  Vector rate = aa.axis() * aa.angle() / dt;
  if (!std::isfinite(rate.norm())) rate.setZero();
  const Vector vel = (pose_.translation() - p0) / dt;
  const Vector acc_world = (vel - v0) / dt;
  last_velocity_ = vel;
  reading_.gyro = rate + noise * (gyro_bias_ + options_.gyro_noise_rad_s * Vector(rng_.normal(), rng_.normal(), rng_.normal()));
  reading_.accel = pose_.linear().transpose() * (acc_world + Vector(0, 0, kGravity)) +
                   noise * (accel_bias_ + options_.accel_noise_m_s2 * Vector(rng_.normal(), rng_.normal(), rng_.normal()));
  reading_.time_s += dt;
  reading_.at_rest = false;
  reading_.compass_yaw.reset();
  rest_time_ = 0;
  const double moved = (pose_.translation() - p0).head<2>().norm();
  travelled_ += (pose_.translation() - p0).norm();
  if ((pose_.translation() - track_.back()).norm() >= 0.05) track_.push_back(pose_.translation());
  no_progress_s_ = (std::abs(v) > 0.05 && moved < 0.1 * std::abs(v) * dt) ? no_progress_s_ + dt : 0;
  checkSafety();
}

void SimulatedRover::rest(double dt_s) {
  const double noise = options_.noise_free ? 0.0 : 1.0;
  reading_.time_s += dt_s;
  rest_time_ += dt_s;
  last_velocity_.setZero();
  reading_.at_rest = rest_time_ >= options_.rest_settle_s;
  // At rest the readings are averages over the rest (20 Hz samples): the noise shrinks, the bias stays.
  const double averaged = 1 / std::sqrt(std::max(1.0, dt_s / 0.05));
  reading_.gyro = noise * (gyro_bias_ + averaged * options_.gyro_noise_rad_s * Vector(rng_.normal(), rng_.normal(), rng_.normal()));
  reading_.accel = pose_.linear().transpose() * Vector(0, 0, kGravity) +
                   noise * (accel_bias_ + averaged * options_.accel_noise_m_s2 * Vector(rng_.normal(), rng_.normal(), rng_.normal()));
  if (reading_.at_rest) reading_.compass_yaw = wrapPi(yaw_ + noise * options_.compass_noise_rad * rng_.normal());
  else reading_.compass_yaw.reset();
}

void SimulatedRover::checkSafety() {
  const Vector rpy = rollPitchYaw(pose_.linear());
  const double roll = rpy.x(), pitch = rpy.y();
  if (std::abs(roll) > options_.tip_roll_deg * kDegree || std::abs(pitch) > options_.tip_pitch_deg * kDegree) {
    ++tipovers_;
    halted_ = "tip-over (roll " + std::to_string(roll / kDegree) + " deg, pitch " + std::to_string(pitch / kDegree) + " deg)";
    return;
  }
  const Point p = pose_.translation();
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  const double hx = 0.5 * options_.length_m + options_.body_margin_m, hy = 0.5 * options_.width_m + options_.body_margin_m;
  for (const Rock& rock : world_.rocks) {
    const double dx = rock.center.x() - p.x(), dy = rock.center.y() - p.y();
    if (std::abs(dx) > 1.5 || std::abs(dy) > 1.5) continue;
    if (rock.height <= options_.ground_clearance_m) continue;  // driven over
    if (rectDistance(c * dx + s * dy, -s * dx + c * dy, hx, hy) <= rock.radius) {
      ++collisions_;
      halted_ = "collision with a rock " + std::to_string(rock.height) + " m tall at (" + std::to_string(rock.center.x()) + ", " +
                std::to_string(rock.center.y()) + ")";
      return;
    }
  }
  if (no_progress_s_ >= options_.stuck_after_s) halted_ = "stuck (no progress for " + std::to_string(options_.stuck_after_s) + " s)";
}

}  // namespace itmnav::sim
