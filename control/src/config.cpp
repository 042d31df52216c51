#include <cmath>
#include <sstream>

#include "edgetrack/control/config.hpp"

namespace edgetrack::control {
namespace {

class Checker {
 public:
  void finite(const char* field, double v) {
    if (!std::isfinite(v)) add(field, v, "must be finite");
  }
  void positive(const char* field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) add(field, v, "must be > 0");
  }
  void non_negative(const char* field, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) add(field, v, "must be >= 0");
  }
  void negative(const char* field, double v) {
    if (!(v < 0.0) || !std::isfinite(v)) add(field, v, "must be negative (the paper's convention; k = -3/settling)");
  }
  void in_range(const char* field, double v, double lo, double hi, const char* what) {
    if (!(v >= lo && v <= hi)) add(field, v, what);
  }
  void fail(const std::string& message) { errors.push_back(message); }
  std::vector<std::string> errors;

 private:
  void add(const char* field, double v, const char* what) {
    std::ostringstream os;
    os << field << " " << what << " (got " << v << ")";
    errors.push_back(os.str());
  }
};

}  // namespace

const char* to_string(RobotKind kind) {
  switch (kind) {
    case RobotKind::SkidSteer: return "skid";
    case RobotKind::CarLike: return "car";
    case RobotKind::FourWheelSteering: return "4ws";
  }
  return "?";
}

const char* to_string(Side side) { return side == Side::Left ? "left" : "right"; }

std::vector<std::string> validate(const ControllerConfig& c) {
  Checker k;
  k.finite("y_d", c.y_d);
  if (c.y_d == 0.0) {
    k.fail("y_d must not be 0: its sign says where the structure is (> 0: right)");
  } else if (std::abs(c.y_d) < 0.01) {
    // A denormal y_d (1e-320) passed as "not 0" and printed as 0.000000.
    std::ostringstream m;
    m << "y_d must be at least 0.01 m from the structure (got " << c.y_d << " m): the reference point would be on it";
    k.fail(m.str());
  }
  k.non_negative("v_desired", c.v_desired);
  k.positive("geometry.wheelbase", c.geometry.wheelbase);
  k.non_negative("geometry.half_track", c.geometry.half_track);
  k.positive("geometry.front_length", c.geometry.front_length);
  k.non_negative("geometry.safety_margin", c.geometry.safety_margin);
  k.positive("limits.v_max", c.limits.v_max);
  k.positive("limits.omega_max", c.limits.omega_max);
  k.in_range("limits.steer_max_front", c.limits.steer_max_front, 1e-6, deg2rad(80.0), "must be in (0, 80°]");
  k.in_range("limits.steer_max_rear", c.limits.steer_max_rear, 0.0, deg2rad(80.0), "must be in [0, 80°]");
  k.positive("limits.steer_rate_max_front", c.limits.steer_rate_max_front);
  k.positive("limits.steer_rate_max_rear", c.limits.steer_rate_max_rear);
  k.negative("gains.k_y", c.gains.k_y);
  k.negative("gains.k_theta", c.gains.k_theta);
  k.negative("gains.k_r", c.gains.k_r);
  k.in_range("speed_profile.threshold", c.speed_profile.threshold, 1e-3, kPi, "must be in (0, 180°]");
  k.in_range("speed_profile.plateau", c.speed_profile.plateau, 0.0, 0.999, "must be in [0, 1)");
  k.in_range("rear_switch.threshold", c.rear_switch.threshold, 0.0, kPi / 2, "must be in [0, 90°]");
  k.non_negative("rear_switch.smooth_width", c.rear_switch.smooth_width);
  k.positive("guards.alpha_min", c.guards.alpha_min);
  k.in_range("guards.theta_d_max", c.guards.theta_d_max, 1e-3, deg2rad(89.0), "must be in (0, 89°]");
  k.in_range("guards.fallback_start", c.guards.fallback_start, 0.0, deg2rad(89.0), "must be in [0, 89°]");
  k.in_range("guards.fallback_end", c.guards.fallback_end, c.guards.fallback_start, deg2rad(89.9),
             "must be in [fallback_start, 89.9°]");
  return k.errors;
}

}  // namespace edgetrack::control
