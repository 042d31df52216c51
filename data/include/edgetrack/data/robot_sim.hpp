#pragma once
// Kinematic simulation of skid-steer, car-like and 4WS robots in Cartesian
// world coordinates, with first-order actuator lag, rate limits and
// saturation, integrated at a fixed step.
//   x' = v cos(psi + dR), y' = v sin(psi + dR), psi' = v cos dR (tan dF - tan dR) / L
// (skid-steer: dR = 0 and psi' = omega). Optional constant sideslip angles
// are added to the steering angles of the 4WS robot (extended kinematic model).
#include "edgetrack/control/config.hpp"
#include "edgetrack/control/types.hpp"
#include "edgetrack/data/path.hpp"

namespace edgetrack::data {

// 95 % settling times of the first-order actuator lags (tau = settling / 3).
struct ActuatorLags {
  double v_settling = 0.2;      // s
  double omega_settling = 0.1;  // s (skid-steer yaw rate)
  double steer_settling = 0.2;  // s (each steering axle)
};

struct RobotSimConfig {
  control::RobotKind kind = control::RobotKind::FourWheelSteering;
  double wheelbase = 1.2;  // m
  control::Limits limits{};
  ActuatorLags lags{};
  double slip_front = 0.0;  // rad, constant sideslip (4WS / car-like)
  double slip_rear = 0.0;   // rad
  double step = 0.002;      // s, integration step
};

class RobotSimulator {
 public:
  RobotSimulator(const RobotSimConfig& config, const Pose2& start,
                 const control::Command& actuators = {});
  // Applies `command` (held constant) for `duration` seconds.
  void advance(const control::Command& command, double duration);

  const Pose2& pose() const { return pose_; }
  // The actuators' actual state (what a real robot's encoders report).
  const control::Command& actuators() const { return act_; }
  double time() const { return time_; }
  double distance() const { return distance_; }

 private:
  void integrate(double dt);
  double lagged(double current, double target, double settling, double rate, double limit,
                double dt) const;

  RobotSimConfig config_;
  Pose2 pose_;
  control::Command act_;
  double time_ = 0.0;
  double distance_ = 0.0;
};

}  // namespace edgetrack::data
