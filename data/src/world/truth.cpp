// Factored out of SequenceGenerator so the closed-loop simulation computes the
// truth exactly as the datasets do.
#include "edgetrack/data/truth.hpp"

#include <cmath>

#include "edgetrack/control/laws.hpp"

namespace edgetrack::data {

Pose3 pose_on_ground(const Ground& ground, const Pose2& pose) {
  const double yaw = control::wrap_angle(pose.yaw);
  Pose3 q;
  q.x = pose.x;
  q.y = pose.y;
  q.z = ground.height(pose.x, pose.y);
  const Eigen::Vector2d g = ground.gradient(pose.x, pose.y);
  const double fwd = g.x() * std::cos(yaw) + g.y() * std::sin(yaw);    // dz per m ahead
  const double left = -g.x() * std::sin(yaw) + g.y() * std::cos(yaw);  // dz per m to the left
  q.pitch = -std::atan(fwd);  // REP-103: pitch > 0 is nose down
  q.roll = std::atan(left);   // roll > 0: left side up
  q.yaw = yaw;
  return q;
}

FrenetTruth::FrenetTruth(const World& world)
    : world_(&world), hints_(world.pieces.size(), std::nullopt) {}

TruthSample FrenetTruth::at(const Pose2& pose) {
  TruthSample out;
  const Pose2 p2{pose.x, pose.y, control::wrap_angle(pose.yaw)};
  out.route_distance = world_->route.project(p2, route_hint_, 3.0).state.s;
  route_hint_ = out.route_distance;
  const EdgePiece& piece = active_piece(*world_, out.route_distance);
  const std::size_t pi = static_cast<std::size_t>(&piece - world_->pieces.data());
  const Projection proj = piece.edge.project(p2, hints_[pi], 3.0);
  hints_[pi] = proj.state.s;
  out.piece = &piece;
  if (proj.inside) {
    control::FrenetState st = proj.state;
    st.s += piece.s_offset;
    out.frenet = st;
  }
  return out;
}

}  // namespace edgetrack::data
