#include "common/controller_slot.hpp"

#include <stdexcept>

namespace edgetrack::apps {

control::Controller& ControllerSlot::build(control::ControllerConfig cc) {
  const auto errors = control::validate(cc);
  if (!errors.empty()) throw std::invalid_argument(errors.front());
  y_d_ = cc.y_d;
  return controller_.emplace(cc);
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

}  // namespace edgetrack::apps
