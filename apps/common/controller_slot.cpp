#include "common/controller_slot.hpp"

#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace edgetrack::apps {

// The Controller validates its configuration itself. It is built aside, so
// an invalid configuration leaves the current controller as it was.
control::Controller& ControllerSlot::build(control::ControllerConfig cc) {
  std::optional<control::Controller> next;
  try {
    next.emplace(cc);
  } catch (const std::invalid_argument&) {
    // The constructor lists every invalid field; the slot reports the first,
    // on one line (validate() runs again on this failure only).
    const auto errors = control::validate(cc);
    if (errors.empty()) throw;
    throw std::invalid_argument(errors.front());
  }
  controller_ = std::move(next);
  y_d_ = cc.y_d;
  return *controller_;
}

control::Controller& ControllerSlot::for_offset(double y_d) {
  if (has_offset(y_d)) return *controller_;
  control::ControllerConfig cc = base_;
  cc.y_d = y_d;
  return build(cc);
}

control::Controller& ControllerSlot::at_speed(double v) {
  if (!controller_) throw std::logic_error("ControllerSlot::at_speed before for_offset");
  if (controller_->config().v_desired == v) return *controller_;
  control::ControllerConfig cc = controller_->config();
  cc.v_desired = v;
  return build(cc);
}

std::string format_offset(double y_d) {
  std::ostringstream os;
  os << y_d;
  return os.str();
}

}  // namespace edgetrack::apps
