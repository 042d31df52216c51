#pragma once
// The paper's control laws as pure functions (state, parameters) -> value.
// Equation numbers refer to Deremetz et al., ICINCO 2019.
#include "edgetrack/control/config.hpp"
#include "edgetrack/control/types.hpp"

namespace edgetrack::control {

// Wraps to (-pi, pi].
double wrap_angle(double angle);

// alpha = 1 - y c(s), the factor of Eq. (2), (4) and (6).
double alpha_factor(double y, double curvature);

// Eq. (6): desired theta_2 (= theta + delta_R) so that e_y' = k_y e_y.
// alpha must be > 0 (callers floor it, see Guards::alpha_min).
double desired_heading(double e_y, double alpha, double k_y);

// Eq. (26): a = (1 - cos gamma) / c, gamma = atan(L1 c), written in a form
// without the 0/0 at c = 0. Signed: > 0 when Γ curves towards the robot on
// the given side (inside of the turn), < 0 when it curves away.
double structure_offset(double front_length, double curvature, Side side);

struct CollisionBounds {
  double right = -kPi / 2;  // lower bound on the body heading theta
  double left = kPi / 2;    // upper bound
  double ratio = 1.0;       // (±y - T - a) / L1 on the structure's side
  bool overlap = false;     // ratio <= -1: the front already overlaps Γ
};

// Eq. (25) solved for theta_col on the structure's side:
//   right: theta_col_right = -asin((y - T' - a) / L1)
//   left:  theta_col_left  =  asin((-y - T' - a) / L1)
// with T' = T + safety margin. The other side keeps the default ±90°.
// ratio >= 1 (far from the structure) gives ∓90°; ratio <= -1 (overlap)
// gives ±90° pointing AWAY from the structure: the clamp then orders the
// strongest turn away that Guards::theta_d_max allows.
CollisionBounds collision_bounds(double y, double curvature, Side side, const Geometry& geometry);

struct ClampedHeading {
  double theta_d = 0.0;  // clamped target for theta_2 = theta + delta_R
  int clamp = 0;         // -1: right bound active, +1: left bound active, 0: none
};

// Eq. (27): the bounds limit the body heading xi = theta_d_raw - delta_R; the
// returned target for theta_2 adds delta_R back.
ClampedHeading clamp_heading(double theta_d_raw, double delta_r, const CollisionBounds& bounds);

// Eq. (10), skid-steer yaw rate (k_theta in 1/s). Written as
//   k (sin θ cos θ - tan θd cos²θ) + c v cos θ / α
// which is finite for every θ.
double skid_yaw_rate(double theta, double theta_d, double curvature, double v, double alpha,
                     double k_theta);

// Fallback when |theta| nears 90°, where Eq. (10) and (17) lose their grip
// (their feedback term vanishes at 90° and changes sign beyond for Eq. (10)):
// a proportional law on the wrapped angle difference.
double fallback_yaw_rate(double theta, double theta_d, double k_theta);

// Weight of the fallback, 0 below Guards::fallback_start, 1 above fallback_end,
// smoothstep in between.
double fallback_weight(double theta, const Guards& guards);

// Section 4.2 speed profile, continuous in the wrapped difference.
double speed_factor(double theta, double theta_d, const SpeedProfile& profile);

// Eq. (17), front steering of car-like (delta_r = 0) and 4WS robots,
// k_theta in 1/m. Written with cos³θ2 · tan θ2 = sin θ2 cos²θ2 so it is finite
// at θ2 = ±90°.
double front_steering(double theta2, double theta_d, double curvature, double alpha,
                      double delta_r, double wheelbase, double k_theta);

// Heading change the fallback asks for: theta_d - theta wrapped, except that a
// robot which moves while it turns (car-like, 4WS) never turns through the
// heading that points straight at the structure (+90° for a structure on the
// left, -90° on the right); it takes the long way round instead.
double fallback_turn(double theta, double theta_d, Side side, bool avoid_structure);

// Front steering of the fallback: the yaw rate per metre -k * fallback_turn
// turned into a steering angle with the same rear angle.
double fallback_front_steering(double theta2, double theta_d, double delta_r, double wheelbase,
                               double k_theta, Side side);

// Eq. (24), and its smooth commutation: theta_r from theta_d.
double rear_reference(double theta_d, const RearSwitch& rear_switch);

// Eq. (22): rear steering so that e_r = tan θ - tan θ_r obeys e_r' = k_r e_r
// (Eq. (23)).
double rear_steering(double theta, double theta_d, double theta_r, double k_r, double k_theta);

// Eq. (3): yaw rate implied by the steering angles.
double implied_yaw_rate(double v, double delta_f, double delta_r, double wheelbase);

}  // namespace edgetrack::control
