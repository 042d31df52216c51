#include <cmath>
#include <cstdio>

#include "edgetrack/control/controller.hpp"
#include "edgetrack/data/robot_presets.hpp"

int main() {
  edgetrack::control::Controller controller(
      edgetrack::data::robot_preset(edgetrack::control::RobotKind::CarLike).controller);
  const auto r = controller.step({0.0, -2.0, 0.0, 0.0}, {}, 0.02);
  std::printf("delta_f = %.4f\n", r.command.delta_f);
  return std::isfinite(r.command.delta_f) && r.command.delta_f > 0.0 ? 0 : 1;
}
