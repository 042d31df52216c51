#include "edgetrack/data/odometry.hpp"

#include <cmath>

namespace edgetrack::data {

OdometrySim::OdometrySim(const OdometryConfig& config, const Pose3& start, unsigned seed)
    : cfg_(config), pose_(start), rng_(seed) {}

const Pose3& OdometrySim::step(double v, double omega, double dt, double roll, double pitch) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double v_m = (1.0 + cfg_.scale_error) * v + cfg_.speed_noise * n01(rng_);
  const double w_m = cfg_.use_gyro ? omega + cfg_.gyro_bias + cfg_.gyro_noise * n01(rng_)
                                   : omega + cfg_.yaw_rate_bias + cfg_.yaw_rate_noise * n01(rng_);
  // Midpoint rule in yaw; the travelled distance is projected on the
  // horizontal plane with the pitch (pitch > 0: nose down, z decreases).
  const double yaw_mid = pose_.yaw + 0.5 * w_m * dt;
  const double pitch_mid = 0.5 * (pose_.pitch + pitch);
  const double d = v_m * dt;
  pose_.x += d * std::cos(pitch_mid) * std::cos(yaw_mid);
  pose_.y += d * std::cos(pitch_mid) * std::sin(yaw_mid);
  pose_.z -= d * std::sin(pitch_mid);
  pose_.yaw = std::remainder(pose_.yaw + w_m * dt, 2.0 * 3.14159265358979323846);
  pose_.roll = roll;
  pose_.pitch = pitch;
  return pose_;
}

}  // namespace edgetrack::data
