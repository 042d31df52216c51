#pragma once
// Built-in robot presets. config/robots/*.yaml are complete copies of these
// (a test keeps them equal); a field missing from a user's file takes the
// value of the preset of its robot kind.
#include "edgetrack/control/config.hpp"
#include "edgetrack/data/robot_sim.hpp"

namespace edgetrack::data {

struct RobotModel {
  control::ControllerConfig controller{};
  ActuatorLags lags{};
};

// skid: the paper's 25 kg indoor robot; 4ws: its 520 kg outdoor robot;
// car: a car-like robot of the same family.
RobotModel robot_preset(control::RobotKind kind);

// The simulator configuration that matches a robot model.
RobotSimConfig sim_config(const RobotModel& model);

}  // namespace edgetrack::data
