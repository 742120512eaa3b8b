// A skid-steered four-wheel rover the size of a Pioneer P2-AT, driven on the true terrain:
// pose from the four wheel contacts (height, roll, pitch), slip that grows in turns and on
// slopes, wheel encoders, a 3-axis gyro and accelerometer with bias and noise, a compass
// valid only at rest, and safety monitors against the ground truth (rock collisions,
// tip-over, stuck). Scans are cast from the true pose.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "itmnav/core/rover_interface.h"
#include "itmnav/sim/lidar.h"
#include "itmnav/sim/random.h"
#include "itmnav/spatial/ray_caster.h"
#include "itmnav/sim/terrain.h"

namespace itmnav::sim {

struct RoverSimOptions {
  double length_m = 0.63, width_m = 0.50;  ///< wheel contacts at (+-length/2, +-width/2)
  double track_m = 0.40;                   ///< effective track width for skid steering
  double ground_clearance_m = 0.08;        ///< rocks taller than this under the body are collisions
  double body_margin_m = 0.02;             ///< collision test inflates the body by this
  double max_speed = 0.7, max_turn_rate = 1.5;  ///< actuator limits
  double slip_straight = 0.02;             ///< longitudinal slip on the flat (fraction of wheel speed lost)
  double slip_per_slope = 0.25;            ///< extra slip per radian of uphill pitch (4 % more at 10 degrees)
  double slip_turn = 0.25;                 ///< share of the commanded turn rate lost to skidding
  double slip_noise = 0.01;                ///< std of the random part of the slips
  double gyro_bias_rad_s = 0.002, gyro_noise_rad_s = 0.002;  ///< per-axis bias std, white noise std
  double accel_bias_m_s2 = 0.02, accel_noise_m_s2 = 0.05;
  double compass_noise_rad = 0.01;         ///< compass std at rest
  double encoder_counts_per_m = 2000;      ///< encoder quantization
  double rest_settle_s = 0.5;              ///< compass valid after this long at rest
  double tip_roll_deg = 30, tip_pitch_deg = 35;
  double stuck_after_s = 10;               ///< commanded motion with no progress for this long
  double max_climb_deg = 28;               ///< steeper than this uphill: the wheels spin in place
  std::uint64_t seed = 1;
  bool noise_free = false;                 ///< no slip randomness, no sensor noise or bias
};

class SimulatedRover : public RoverInterface {
 public:
  /// Places the rover at (x, y) heading `yaw` on the world's surface.
  SimulatedRover(const World& world, const spatial::RayCaster& caster, const LidarOptions& lidar, double x, double y, double yaw,
                 const RoverSimOptions& options = {});

  PolarScan scan() override;
  Pose sensorMount() const override;
  void drive(double v, double omega, double dt_s) override;
  void rest(double dt_s) override;
  ProprioceptiveReading read() const override { return reading_; }
  std::optional<std::string> halted() const override { return halted_; }
  double trackWidth() const override { return options_.track_m; }

  // Ground truth, for the experiments and safety reports (the executive never sees these).
  Pose truePose() const { return pose_; }
  double distanceTravelled() const { return travelled_; }
  int collisions() const { return collisions_; }
  int tipovers() const { return tipovers_; }
  const std::vector<Point>& trueTrack() const { return track_; }

 private:
  void settle(double x, double y, double yaw);  ///< z, roll, pitch from the wheel contacts
  void step(double v, double omega, double dt);
  void checkSafety();
  const World& world_;
  const spatial::RayCaster& caster_;
  LidarOptions lidar_;
  RoverSimOptions options_;
  Rng rng_;
  Pose pose_ = Pose::Identity();
  double yaw_ = 0;
  Vector gyro_bias_ = Vector::Zero(), accel_bias_ = Vector::Zero();
  Vector last_velocity_ = Vector::Zero();
  ProprioceptiveReading reading_;
  double rest_time_ = 0, no_progress_s_ = 0, travelled_ = 0;
  double left_wheel_m_ = 0, right_wheel_m_ = 0;  // true wheel travel, before quantization
  int collisions_ = 0, tipovers_ = 0, scans_ = 0;
  std::optional<std::string> halted_;
  std::vector<Point> track_;
};

}  // namespace itmnav::sim
