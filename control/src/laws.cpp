#include "edgetrack/control/laws.hpp"

#include <algorithm>
#include <cmath>

namespace edgetrack::control {
namespace {

double smoothstep(double x, double edge0, double edge1) {
  if (edge1 <= edge0) return x < edge0 ? 0.0 : 1.0;
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// tan() of an angle kept a hair inside ±90° so it stays finite.
double bounded_tan(double angle) {
  constexpr double kLimit = kPi / 2 - 1e-6;
  return std::tan(std::clamp(angle, -kLimit, kLimit));
}

}  // namespace

double wrap_angle(double angle) {
  if (!std::isfinite(angle)) return angle;
  double a = std::fmod(angle + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  a -= kPi;
  return a <= -kPi ? kPi : a;  // (-pi, pi]
}

double alpha_factor(double y, double curvature) { return 1.0 - y * curvature; }

// Eq. (6)
double desired_heading(double e_y, double alpha, double k_y) { return std::atan(k_y * e_y / alpha); }

// Eq. (26): (1 - cos gamma) / c with cos gamma = 1 / sqrt(1 + u), u = (L1 c)^2,
// rewritten as L1^2 c / (sqrt(1+u) (1 + sqrt(1+u))), exact and smooth at c = 0.
double structure_offset(double front_length, double curvature, Side side) {
  const double u = front_length * front_length * curvature * curvature;
  const double r = std::sqrt(1.0 + u);
  const double a = front_length * front_length * curvature / (r * (1.0 + r));
  // Γ curving left (c > 0) comes towards a robot on its left, i.e. a
  // structure on the robot's right.
  return side == Side::Right ? a : -a;
}

// Eq. (25): y = a + T + L1 sin(theta_col), solved on the structure's side.
CollisionBounds collision_bounds(double y, double curvature, Side side, const Geometry& geometry) {
  CollisionBounds b;
  const double t = geometry.half_track + geometry.safety_margin;
  const double a = structure_offset(geometry.front_length, curvature, side);
  const double lateral = side == Side::Right ? y : -y;  // distance on the robot's side
  b.ratio = (lateral - t - a) / geometry.front_length;
  b.overlap = b.ratio <= -1.0;
  const double angle = std::asin(std::clamp(b.ratio, -1.0, 1.0));
  if (side == Side::Right) {
    b.right = -angle;
  } else {
    b.left = angle;
  }
  return b;
}

// Eq. (27), acting on xi = arctan(k_y e_y / alpha) - delta_R.
ClampedHeading clamp_heading(double theta_d_raw, double delta_r, const CollisionBounds& bounds) {
  const double xi = theta_d_raw - delta_r;
  ClampedHeading out{theta_d_raw, 0};
  if (xi > bounds.left) {
    out = {bounds.left + delta_r, +1};
  } else if (xi < bounds.right) {
    out = {bounds.right + delta_r, -1};
  }
  return out;
}

// Eq. (10)
double skid_yaw_rate(double theta, double theta_d, double curvature, double v, double alpha,
                     double k_theta) {
  const double c = std::cos(theta);
  const double feedback = std::sin(theta) * c - bounded_tan(theta_d) * c * c;  // e_theta cos^2
  return k_theta * feedback + curvature * v * c / alpha;
}

double fallback_yaw_rate(double theta, double theta_d, double k_theta) {
  return k_theta * wrap_angle(theta - theta_d);
}

double fallback_weight(double theta, const Guards& guards) {
  return smoothstep(std::abs(wrap_angle(theta)), guards.fallback_start, guards.fallback_end);
}

// Section 4.2
double speed_factor(double theta, double theta_d, const SpeedProfile& profile) {
  const double d = std::abs(wrap_angle(theta - theta_d));
  const double full = profile.plateau * profile.threshold;
  if (d <= full) return 1.0;
  if (d >= profile.threshold) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * (d - full) / (profile.threshold - full)));
}

// Eq. (17), without the OCR's trailing "+ 1/(17)".
double front_steering(double theta2, double theta_d, double curvature, double alpha,
                      double delta_r, double wheelbase, double k_theta) {
  const double c2 = std::cos(theta2);
  // cos^3(θ2) (k e_θ + c / cos^2(θ2)) with e_θ = tan θ2 - tan θd
  const double bracket =
      k_theta * (std::sin(theta2) * c2 * c2 - bounded_tan(theta_d) * c2 * c2 * c2) + curvature * c2;
  return std::atan(std::tan(delta_r) + wheelbase * bracket / (alpha * std::cos(delta_r)));
}

double fallback_turn(double theta, double theta_d, Side side, bool avoid_structure) {
  const double turn = wrap_angle(theta_d - theta);
  if (!avoid_structure) return turn;
  const double facing = side == Side::Left ? kPi / 2 : -kPi / 2;
  // Does the short arc from theta to theta + turn contain `facing`?
  const double to_facing = wrap_angle(facing - theta);
  const bool crosses = turn > 0.0 ? (to_facing > 0.0 && to_facing < turn)
                                  : (to_facing < 0.0 && to_facing > turn);
  return crosses ? turn - std::copysign(2.0 * kPi, turn) : turn;
}

double fallback_front_steering(double theta2, double theta_d, double delta_r, double wheelbase,
                               double k_theta, Side side) {
  const double yaw_per_metre = -k_theta * fallback_turn(theta2, theta_d, side, true);
  return std::atan(std::tan(delta_r) + wheelbase * yaw_per_metre / std::cos(delta_r));
}

// Eq. (24)
double rear_reference(double theta_d, const RearSwitch& rear_switch) {
  const double m = std::abs(theta_d);
  if (!rear_switch.smooth) return m < rear_switch.threshold ? 0.0 : theta_d;
  const double half = 0.5 * rear_switch.smooth_width;
  return smoothstep(m, rear_switch.threshold - half, rear_switch.threshold + half) * theta_d;
}

// Eq. (22)
double rear_steering(double theta, double theta_d, double theta_r, double k_r, double k_theta) {
  const double e_r = bounded_tan(theta) - bounded_tan(theta_r);
  return std::atan(k_r * e_r / k_theta + bounded_tan(theta_d)) - theta;
}

// Eq. (3)
double implied_yaw_rate(double v, double delta_f, double delta_r, double wheelbase) {
  return v * std::cos(delta_r) * (std::tan(delta_f) - std::tan(delta_r)) / wheelbase;
}

}  // namespace edgetrack::control
