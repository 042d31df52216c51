#pragma once
// The edge-following controller: Frenet state in, saturated command out, plus
// the diagnostics needed to draw the paper's Fig. 10, 13 and 14.
#include "edgetrack/control/config.hpp"
#include "edgetrack/control/types.hpp"

namespace edgetrack::control {

struct Diagnostics {
  bool input_valid = true;       // false: non-finite state or measurement -> stop
  bool dt_valid = true;          // false: dt <= 0 or non-finite -> commands held
  double e_y = 0.0;              // y - y_d, m
  double alpha = 1.0;            // 1 - y c, after the floor
  bool alpha_floored = false;    // alpha was <= Guards::alpha_min
  double theta_d_raw = 0.0;      // Eq. (6), before the bounds
  double theta_d = 0.0;          // target of theta_2 after Eq. (27) and the cap
  double theta_col_left = kPi / 2;
  double theta_col_right = -kPi / 2;
  double bound_ratio = 1.0;      // (±y - T - a) / L1, see collision_bounds()
  bool overlap = false;          // front already over the structure
  int clamp = 0;                 // Eq. (27): -1 right bound, +1 left bound, 0 none
  bool theta_d_capped = false;   // |theta_d| hit Guards::theta_d_max
  double theta2 = 0.0;           // theta + delta_R (measured)
  double e_theta = 0.0;          // tan theta_2 - tan theta_d (Eq. 8), bounded
  double theta_r = 0.0;          // Eq. (24)
  double e_r = 0.0;              // tan theta - tan theta_r, bounded
  double fallback_weight = 0.0;  // 0: paper's law, 1: large-heading fallback
  double speed_factor = 1.0;     // skid-steer speed profile, 1 otherwise
  bool omega_saturated = false;
  bool front_saturated = false;  // angle limit
  bool front_rate_limited = false;
  bool rear_saturated = false;
  bool rear_rate_limited = false;
};

struct StepResult {
  Command command{};
  Diagnostics diagnostics{};
};

class Controller {
 public:
  // Throws std::invalid_argument listing every invalid field.
  explicit Controller(const ControllerConfig& config);

  // One control step. measured: the actuator state now (the 4WS law needs the
  // current rear angle); dt: time since the previous step, for rate limits.
  // Every returned command is finite and within the configured limits.
  StepResult step(const FrenetState& state, const Command& measured, double dt);

  // Safe stop: v = 0, omega = 0, steering held. Used when the edge is lost.
  StepResult stop(const Command& measured, double dt);

  // Forget the previous command (the next step rate-limits from `measured`).
  void reset();

  const ControllerConfig& config() const { return config_; }
  Side side() const { return side_; }

 private:
  StepResult step_skid(const FrenetState& state, Diagnostics diag);
  StepResult step_steered(const FrenetState& state, const Command& measured, double dt,
                          Diagnostics diag);
  // Shared first stage: e_y, alpha, Eq. (6), (25)-(27).
  void desired_heading_stage(const FrenetState& state, double delta_r, Diagnostics& diag) const;
  double limited(double target, double previous, double rate, double dt, bool& hit) const;

  ControllerConfig config_;
  Side side_;
  bool has_last_ = false;
  Command last_{};
};

}  // namespace edgetrack::control
