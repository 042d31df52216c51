#include "common/footprint.hpp"

#include <cmath>

namespace edgetrack::apps {

double footprint_back(control::RobotKind kind, const control::Geometry& g) {
  return kind == control::RobotKind::SkidSteer ? g.wheelbase / 2 : 0.3;
}

std::array<Eigen::Vector2d, 4> footprint_corners(control::RobotKind kind, const control::Geometry& g,
                                                 const data::Pose2& pose) {
  const Eigen::Vector2d c(pose.x, pose.y);
  const Eigen::Vector2d fw(std::cos(pose.yaw), std::sin(pose.yaw)), lf(-fw.y(), fw.x());
  const double back = footprint_back(kind, g);
  return {c - back * fw + g.half_track * lf, c + g.front_length * fw + g.half_track * lf,
          c + g.front_length * fw - g.half_track * lf, c - back * fw - g.half_track * lf};
}

}  // namespace edgetrack::apps
