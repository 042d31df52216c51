#include "edgetrack/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "edgetrack/control/laws.hpp"

namespace edgetrack::control {
namespace {

bool finite(const FrenetState& s) {
  return std::isfinite(s.s) && std::isfinite(s.y) && std::isfinite(s.theta) &&
         std::isfinite(s.curvature);
}

bool finite(const Command& c) {
  return std::isfinite(c.v) && std::isfinite(c.omega) && std::isfinite(c.delta_f) &&
         std::isfinite(c.delta_r);
}

double bounded_tan(double angle) {
  constexpr double kLimit = kPi / 2 - 1e-6;
  return std::tan(std::clamp(angle, -kLimit, kLimit));
}

double clamp_flag(double value, double limit, bool& hit) {
  const double out = std::clamp(value, -limit, limit);
  hit = hit || out != value;
  return out;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out = "invalid controller configuration:";
  for (const auto& l : lines) out += "\n  " + l;
  return out;
}

}  // namespace

Controller::Controller(const ControllerConfig& config) : config_(config), side_(structure_side(config.y_d)) {
  const auto errors = validate(config_);
  if (!errors.empty()) throw std::invalid_argument(join(errors));
}

void Controller::reset() { has_last_ = false; }

double Controller::limited(double target, double previous, double rate, double dt,
                           bool& hit) const {
  const double step = rate * dt;
  const double out = std::clamp(target, previous - step, previous + step);
  hit = hit || out != target;
  return out;
}

void Controller::desired_heading_stage(const FrenetState& state, double delta_r,
                                       Diagnostics& diag) const {
  const Guards& g = config_.guards;
  diag.e_y = state.y - config_.y_d;
  // alpha <= 0: the reference point is at or beyond Γ's centre of curvature,
  // where the Frenet projection is not unique. Floor it: the law keeps its sign
  // and steers as hard as Eq. (6) allows for the error.
  diag.alpha = alpha_factor(state.y, state.curvature);
  if (diag.alpha < g.alpha_min) {
    diag.alpha = g.alpha_min;
    diag.alpha_floored = true;
  }
  diag.theta_d_raw = desired_heading(diag.e_y, diag.alpha, config_.gains.k_y);
  const CollisionBounds bounds =
      collision_bounds(state.y, state.curvature, side_, config_.geometry);
  diag.theta_col_left = bounds.left;
  diag.theta_col_right = bounds.right;
  diag.bound_ratio = bounds.ratio;
  diag.overlap = bounds.overlap;
  const ClampedHeading clamped = clamp_heading(diag.theta_d_raw, delta_r, bounds);
  diag.clamp = clamped.clamp;
  diag.theta_d = std::clamp(clamped.theta_d, -g.theta_d_max, g.theta_d_max);
  diag.theta_d_capped = diag.theta_d != clamped.theta_d;
}

StepResult Controller::step(const FrenetState& state, const Command& measured, double dt) {
  Diagnostics diag;
  if (!finite(state) || !finite(measured)) {
    StepResult r = stop(finite(measured) ? measured : last_, dt);
    r.diagnostics.input_valid = false;
    return r;
  }
  if (!has_last_) {
    last_ = measured;
    last_.delta_f = std::clamp(last_.delta_f, -config_.limits.steer_max_front, config_.limits.steer_max_front);
    last_.delta_r = std::clamp(last_.delta_r, -config_.limits.steer_max_rear, config_.limits.steer_max_rear);
    if (config_.kind != RobotKind::FourWheelSteering) last_.delta_r = 0.0;
    has_last_ = true;
  }
  diag.dt_valid = std::isfinite(dt) && dt > 0.0;
  if (!diag.dt_valid) dt = 0.0;  // rate limits then hold every steering angle
  StepResult r = config_.kind == RobotKind::SkidSteer ? step_skid(state, diag)
                                                       : step_steered(state, measured, dt, diag);
  last_ = r.command;
  return r;
}

StepResult Controller::stop(const Command& measured, double dt) {
  (void)dt;  // holding the steering needs no rate
  if (!has_last_ && finite(measured)) {
    last_ = measured;
    last_.delta_f = std::clamp(last_.delta_f, -config_.limits.steer_max_front, config_.limits.steer_max_front);
    last_.delta_r = std::clamp(last_.delta_r, -config_.limits.steer_max_rear, config_.limits.steer_max_rear);
    has_last_ = true;
  }
  StepResult r;
  r.command.v = 0.0;
  r.command.omega = 0.0;
  r.command.delta_f = std::isfinite(last_.delta_f) ? last_.delta_f : 0.0;
  r.command.delta_r = std::isfinite(last_.delta_r) ? last_.delta_r : 0.0;
  r.diagnostics.speed_factor = 0.0;
  last_ = r.command;
  return r;
}

StepResult Controller::step_skid(const FrenetState& state, Diagnostics diag) {
  const Limits& lim = config_.limits;
  desired_heading_stage(state, 0.0, diag);
  const double theta = state.theta;
  diag.theta2 = theta;
  diag.e_theta = bounded_tan(theta) - bounded_tan(diag.theta_d);

  StepResult r;
  // Section 4.2: slow down with the heading error, stop and turn beyond it.
  diag.speed_factor = speed_factor(theta, diag.theta_d, config_.speed_profile);
  r.command.v = std::min(config_.v_desired, lim.v_max) * diag.speed_factor;

  const double k = config_.gains.k_theta;
  const double u_paper =
      skid_yaw_rate(theta, diag.theta_d, state.curvature, r.command.v, diag.alpha, k);
  diag.fallback_weight = fallback_weight(theta, config_.guards);
  const double u_fallback = fallback_yaw_rate(theta, diag.theta_d, k);
  const double u = (1.0 - diag.fallback_weight) * u_paper + diag.fallback_weight * u_fallback;
  r.command.omega = clamp_flag(u, lim.omega_max, diag.omega_saturated);
  r.diagnostics = diag;
  return r;
}

StepResult Controller::step_steered(const FrenetState& state, const Command& measured, double dt,
                                    Diagnostics diag) {
  const Limits& lim = config_.limits;
  const double wheelbase = config_.geometry.wheelbase;
  const bool four_ws = config_.kind == RobotKind::FourWheelSteering;
  const double delta_r = four_ws ? std::clamp(measured.delta_r, -lim.steer_max_rear, lim.steer_max_rear) : 0.0;

  desired_heading_stage(state, delta_r, diag);
  diag.theta2 = wrap_angle(state.theta + delta_r);
  diag.e_theta = bounded_tan(diag.theta2) - bounded_tan(diag.theta_d);
  diag.fallback_weight = fallback_weight(diag.theta2, config_.guards);
  const double w = diag.fallback_weight;
  const double k = config_.gains.k_theta;

  StepResult r;
  r.command.v = std::min(config_.v_desired, lim.v_max);

  // Eq. (17) with the current rear angle; blended into the fallback near 90°.
  double delta_f =
      (1.0 - w) * front_steering(diag.theta2, diag.theta_d, state.curvature, diag.alpha, delta_r,
                                 wheelbase, k) +
      w * fallback_front_steering(diag.theta2, diag.theta_d, delta_r, wheelbase, k, side_);

  // omega_max: cap the yaw rate that Eq. (3) gives at the commanded speed.
  if (r.command.v > 1e-6) {
    const double omega = implied_yaw_rate(r.command.v, delta_f, delta_r, wheelbase);
    if (std::abs(omega) > lim.omega_max) {
      const double tan_f = std::tan(delta_r) + std::copysign(lim.omega_max, omega) * wheelbase /
                                                   (r.command.v * std::cos(delta_r));
      delta_f = std::atan(tan_f);
      diag.omega_saturated = true;
    }
  }
  delta_f = clamp_flag(delta_f, lim.steer_max_front, diag.front_saturated);
  r.command.delta_f =
      limited(delta_f, last_.delta_f, lim.steer_rate_max_front, dt, diag.front_rate_limited);

  double delta_r_cmd = 0.0;
  if (four_ws) {
    // Eq. (24) then Eq. (22), fed by the clamped theta_d.
    diag.theta_r = rear_reference(diag.theta_d, config_.rear_switch);
    diag.e_r = bounded_tan(state.theta) - bounded_tan(diag.theta_r);
    const double rear = rear_steering(state.theta, diag.theta_d, diag.theta_r, config_.gains.k_r, k);
    delta_r_cmd = clamp_flag((1.0 - w) * rear, lim.steer_max_rear, diag.rear_saturated);
    delta_r_cmd =
        limited(delta_r_cmd, last_.delta_r, lim.steer_rate_max_rear, dt, diag.rear_rate_limited);
  }
  r.command.delta_r = delta_r_cmd;
  r.command.omega = implied_yaw_rate(r.command.v, r.command.delta_f, r.command.delta_r, wheelbase);
  // The rate limits can keep the steering from backing off fast enough: then
  // slow down so the yaw rate still respects omega_max.
  if (std::abs(r.command.omega) > lim.omega_max) {
    r.command.v *= lim.omega_max / std::abs(r.command.omega);
    r.command.omega = std::copysign(lim.omega_max, r.command.omega);
    diag.omega_saturated = true;
  }
  r.diagnostics = diag;
  return r;
}

}  // namespace edgetrack::control
