#pragma once
// Controller configuration: plain structs with defaults (the paper's 4WS robot).
// Files and flags only fill these; validate() is the one place that checks them.
#include <string>
#include <vector>

#include "edgetrack/control/types.hpp"

namespace edgetrack::control {

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double d) { return d * kPi / 180.0; }
constexpr double rad2deg(double r) { return r * 180.0 / kPi; }

// 95 % settling of a first-order error, e' = k e  =>  k = -3 / d.
constexpr double gain_from_settling(double settling) { return -3.0 / settling; }
constexpr double settling_from_gain(double gain) { return -3.0 / gain; }

struct Geometry {
  double wheelbase = 1.2;      // L, m (car-like / 4WS; skid: axle distance)
  double half_track = 0.6;     // T, m
  double front_length = 1.6;   // L1, m, reference point to the front
  double safety_margin = 0.0;  // m, added to T in Eq. (25): trunk radius, canopy
};

struct Limits {
  double v_max = 2.0;                          // m/s
  double omega_max = 1.5;                      // rad/s
  double steer_max_front = deg2rad(30.0);      // rad
  double steer_max_rear = deg2rad(30.0);       // rad
  double steer_rate_max_front = deg2rad(60.0); // rad/s
  double steer_rate_max_rear = deg2rad(60.0);  // rad/s
};

// All negative (the paper's convention). k_y [1/m]; k_theta [1/m] for the
// car-like / 4WS laws (distance domain), [1/s] for the skid-steer Eq. (10);
// k_r [1/m].
struct Gains {
  double k_y = -0.5;
  double k_theta = -5.0;
  double k_r = -3.0;
};

// Skid-steer speed profile (section 4.2): full speed while the wrapped heading
// error |theta - theta_d| <= plateau * threshold, a cosine ramp down to 0 at
// the threshold, 0 beyond (the robot turns on the spot).
struct SpeedProfile {
  double threshold = deg2rad(30.0);
  double plateau = 0.5;
};

// Rear-steering reference, Eq. (24): theta_r = 0 below the threshold
// (robot parallel to the row), theta_d above. smooth = true blends the two
// with a smoothstep of the given width centred on the threshold.
struct RearSwitch {
  double threshold = deg2rad(15.0);
  bool smooth = false;
  double smooth_width = deg2rad(6.0);
};

// Guards for the singularities of the laws (see docs/control.md).
struct Guards {
  double alpha_min = 0.1;                      // alpha = 1 - y c is floored here
  double theta_d_max = deg2rad(80.0);          // |theta_d| cap: tan stays finite
  double fallback_start = deg2rad(70.0);       // |heading| where the fallback law
  double fallback_end = deg2rad(85.0);         // starts / fully replaces Eq. (10)/(17)
};

struct ControllerConfig {
  RobotKind kind = RobotKind::FourWheelSteering;
  double y_d = -1.5;        // m; sign gives the structure's side (> 0: right)
  double v_desired = 1.0;   // m/s
  Geometry geometry{};
  Limits limits{};
  Gains gains{};
  SpeedProfile speed_profile{};
  RearSwitch rear_switch{};
  Guards guards{};
};

inline Side structure_side(double y_d) { return y_d > 0.0 ? Side::Right : Side::Left; }

// Every problem found, each naming its field ("gains.k_y must be negative ...").
// Empty means valid.
std::vector<std::string> validate(const ControllerConfig& config);

}  // namespace edgetrack::control
