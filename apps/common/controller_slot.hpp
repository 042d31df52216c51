#pragma once
// The controller of a run whose set point changes: follow's supervisor and
// replay rebuild it when a side switch changes y_d, and follow when its
// coasting speed changes v_desired. A rebuild forgets the previous command,
// so rate limits start again from the measured actuators.
#include <optional>
#include <string>

#include "edgetrack/control/controller.hpp"

namespace edgetrack::apps {

class ControllerSlot {
 public:
  // base: the robot's controller configuration (its y_d and v_desired are
  // the defaults the setters fall back on).
  explicit ControllerSlot(control::ControllerConfig base) : base_(std::move(base)) {}
  // The controller for y_d at the base speed, built if y_d differs from the
  // current one. Throws std::invalid_argument (the first invalid field).
  control::Controller& for_offset(double y_d);
  // The current controller at speed v, rebuilt if v differs. Requires a
  // prior for_offset().
  control::Controller& at_speed(double v);
  bool has_offset(double y_d) const { return controller_ && y_d_ == y_d; }

 private:
  control::Controller& build(control::ControllerConfig cc);
  control::ControllerConfig base_;
  std::optional<control::Controller> controller_;
  double y_d_ = 0.0;
};

// y_d for a message, as the user typed it ("%g": 1e-320, not 0.000000).
std::string format_offset(double y_d);

}  // namespace edgetrack::apps
