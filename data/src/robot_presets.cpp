#include "edgetrack/data/robot_presets.hpp"

namespace edgetrack::data {

using control::deg2rad;
using control::RobotKind;

RobotModel robot_preset(RobotKind kind) {
  RobotModel m;
  control::ControllerConfig& c = m.controller;
  c.kind = kind;
  c.gains = {-0.5, -5.0, -3.0};  // k_y: 6 m settling (paper's outdoor test); k_theta = 10 k_y
  switch (kind) {
    case RobotKind::SkidSteer:
      // Wheelbase 0.6 m, LiDAR 0.8 m ahead of the rear wheel (paper, 5.1).
      c.y_d = 1.0;  // paper's indoor test: structure on the right at 1 m
      c.v_desired = 0.5;
      c.geometry = {0.6, 0.25, 0.5, 0.05};
      c.limits.v_max = 1.0;
      c.limits.omega_max = 1.5;
      c.limits.steer_max_front = deg2rad(30.0);  // unused by the skid-steer
      c.limits.steer_max_rear = 0.0;
      m.lags = {0.1, 0.1, 0.1};
      break;
    case RobotKind::CarLike:
      c.y_d = -1.5;
      c.v_desired = 1.0;
      c.geometry = {1.0, 0.4, 1.3, 0.1};
      c.limits.v_max = 2.0;
      c.limits.omega_max = 1.0;
      c.limits.steer_max_front = deg2rad(35.0);
      c.limits.steer_max_rear = 0.0;
      c.limits.steer_rate_max_front = deg2rad(60.0);
      m.lags = {0.2, 0.2, 0.2};
      break;
    case RobotKind::FourWheelSteering:
      // Wheelbase 1.2 m, half-track 0.6 m, LiDAR 1.8 m ahead of the rear axle.
      c.y_d = -1.5;  // paper's outdoor test: row on the left at 1.5 m
      c.v_desired = 1.0;
      c.geometry = {1.2, 0.6, 1.6, 0.1};
      c.limits.v_max = 2.0;
      c.limits.omega_max = 1.0;
      c.limits.steer_max_front = deg2rad(30.0);
      c.limits.steer_max_rear = deg2rad(30.0);
      c.limits.steer_rate_max_front = deg2rad(60.0);
      c.limits.steer_rate_max_rear = deg2rad(60.0);
      m.lags = {0.2, 0.2, 0.2};
      break;
  }
  return m;
}

RobotSimConfig sim_config(const RobotModel& model) {
  RobotSimConfig s;
  s.kind = model.controller.kind;
  s.wheelbase = model.controller.geometry.wheelbase;
  s.limits = model.controller.limits;
  s.lags = model.lags;
  return s;
}

}  // namespace edgetrack::data
