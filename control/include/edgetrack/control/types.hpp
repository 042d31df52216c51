#pragma once
// Plain input/output types of the controller. SI units, ROS REP-103 signs.

namespace edgetrack::control {

// Frenet state of the reference point with respect to the edge Γ (oriented in
// the direction of travel). y > 0: robot on the LEFT of Γ; c > 0: Γ turns left.
struct FrenetState {
  double s = 0.0;          // m, arc length (origin arbitrary)
  double y = 0.0;          // m, signed lateral distance
  double theta = 0.0;      // rad, robot heading minus tangent heading, (-pi, pi]
  double curvature = 0.0;  // 1/m
};

enum class RobotKind { SkidSteer, CarLike, FourWheelSteering };

// Where the followed structure is, seen from the robot. y_d > 0 <=> Right.
enum class Side { Left, Right };

// A command, or the measured actuator state (same fields).
// Skid-steer uses (v, omega); car-like and 4WS use (v, delta_f, delta_r) and
// omega is the yaw rate they imply, Eq. (3).
struct Command {
  double v = 0.0;        // m/s, longitudinal speed of the reference point
  double omega = 0.0;    // rad/s, yaw rate
  double delta_f = 0.0;  // rad, front steering angle
  double delta_r = 0.0;  // rad, rear steering angle
};

const char* to_string(RobotKind kind);
const char* to_string(Side side);

}  // namespace edgetrack::control
