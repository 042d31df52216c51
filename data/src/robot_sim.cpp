#include "edgetrack/data/robot_sim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edgetrack/control/laws.hpp"

namespace edgetrack::data {

using control::RobotKind;

RobotSimulator::RobotSimulator(const RobotSimConfig& config, const Pose2& start,
                               const control::Command& actuators)
    : config_(config), pose_(start), act_(actuators) {}

double RobotSimulator::lagged(double current, double target, double settling, double rate,
                              double limit, double dt) const {
  target = std::clamp(target, -limit, limit);
  const double gain = settling > 0.0 ? 1.0 - std::exp(-3.0 * dt / settling) : 1.0;
  double change = gain * (target - current);
  if (std::isfinite(rate)) change = std::clamp(change, -rate * dt, rate * dt);
  return std::clamp(current + change, -limit, limit);
}

void RobotSimulator::advance(const control::Command& command, double duration) {
  const control::Limits& lim = config_.limits;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double remaining = duration;
  while (remaining > 1e-12) {
    const double dt = std::min(config_.step, remaining);
    act_.v = lagged(act_.v, command.v, config_.lags.v_settling, kInf, lim.v_max, dt);
    if (config_.kind == RobotKind::SkidSteer) {
      act_.omega = lagged(act_.omega, command.omega, config_.lags.omega_settling, kInf,
                          lim.omega_max, dt);
      act_.delta_f = act_.delta_r = 0.0;
    } else {
      act_.delta_f = lagged(act_.delta_f, command.delta_f, config_.lags.steer_settling,
                            lim.steer_rate_max_front, lim.steer_max_front, dt);
      act_.delta_r = config_.kind == RobotKind::FourWheelSteering
                         ? lagged(act_.delta_r, command.delta_r, config_.lags.steer_settling,
                                  lim.steer_rate_max_rear, lim.steer_max_rear, dt)
                         : 0.0;
    }
    integrate(dt);
    remaining -= dt;
  }
}

void RobotSimulator::integrate(double dt) {
  // Inputs are constant over the step: the motion is an exact arc.
  double heading_offset = 0.0;  // direction of travel relative to the body
  double yaw_rate = 0.0;
  const double v = act_.v;
  if (config_.kind == RobotKind::SkidSteer) {
    yaw_rate = act_.omega;
  } else {
    const double df = act_.delta_f + config_.slip_front;
    const double dr = act_.delta_r + config_.slip_rear;
    heading_offset = dr;
    yaw_rate = v * std::cos(dr) * (std::tan(df) - std::tan(dr)) / config_.wheelbase;  // Eq. (3)
  }
  act_.omega = yaw_rate;
  const double dpsi = yaw_rate * dt;
  const double course = pose_.yaw + heading_offset;
  // sin(x)/x handles the straight-line limit.
  const double k = std::abs(dpsi) < 1e-9 ? 1.0 - dpsi * dpsi / 6.0 : std::sin(0.5 * dpsi) / (0.5 * dpsi);
  const double chord = v * dt * k;
  pose_.x += chord * std::cos(course + 0.5 * dpsi);
  pose_.y += chord * std::sin(course + 0.5 * dpsi);
  pose_.yaw = control::wrap_angle(pose_.yaw + dpsi);
  time_ += dt;
  distance_ += std::abs(v) * dt;
}

}  // namespace edgetrack::data
