#pragma once
// Wheel odometry with the errors that make it drift on a field robot: a speed
// scale error (tyre radius, slip), a yaw-rate bias (track width error, uneven
// traction), white noise; optionally a gyro replaces the wheels' yaw rate.
// Roll and pitch come from the IMU's gravity estimate (taken as exact here).
#include <random>

#include "edgetrack/data/pose3.hpp"

namespace edgetrack::data {

struct OdometryConfig {
  double scale_error = 0.02;     // fraction: measured speed = (1 + scale_error) true speed
  double speed_noise = 0.02;     // m/s, sigma per step
  double yaw_rate_bias = 0.001;  // rad/s (~3.4 deg/min), wheel-derived yaw rate
  double yaw_rate_noise = 0.01;  // rad/s, sigma per step
  bool use_gyro = false;         // true: yaw rate from a gyro instead of the wheels
  double gyro_bias = 0.0003;     // rad/s (~1 deg/min, a MEMS gyro after warm-up)
  double gyro_noise = 0.002;     // rad/s, sigma per step
};

class OdometrySim {
 public:
  OdometrySim(const OdometryConfig& config, const Pose3& start, unsigned seed);

  // Advances by one step of dt seconds during which the true base moved at
  // speed v (m/s, along its heading) and yaw rate omega (rad/s); the true
  // roll and pitch at the end of the step are copied (IMU).
  const Pose3& step(double v, double omega, double dt, double roll, double pitch);
  const Pose3& pose() const { return pose_; }

 private:
  OdometryConfig cfg_;
  Pose3 pose_;
  std::mt19937_64 rng_;
};

}  // namespace edgetrack::data
