#include "edgetrack/data/closed_loop.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "edgetrack/control/laws.hpp"

namespace edgetrack::data {

using control::kPi;
using control::Side;

PathKind path_kind_from_string(const std::string& name) {
  if (name == "straight") return PathKind::Straight;
  if (name == "circle") return PathKind::Circle;
  if (name == "scurve") return PathKind::SCurve;
  if (name == "corner") return PathKind::Corner;
  if (name == "corner-convex") return PathKind::CornerConvex;
  throw std::invalid_argument("unknown path '" + name +
                              "' (straight|circle|scurve|corner|corner-convex)");
}

Path2 reference_path(PathKind kind, Side structure_side, const PathOptions& o) {
  const Pose2 start{0.0, 0.0, 0.0};
  switch (kind) {
    case PathKind::Straight:
      return Path2::from_segments(start, {{o.length, 0.0, 0.0}});
    case PathKind::Circle: {
      const double c = o.turn / o.radius;
      return Path2::from_segments(start, {{3.0, 0.0, 0.0}, {o.length - 3.0, c, c}});
    }
    case PathKind::SCurve: {
      const double c = 1.0 / o.radius;
      return Path2::from_segments(start, {{8.0, 0.0, 0.0},
                                          {6.0, 0.0, c},
                                          {12.0, c, c},
                                          {10.0, c, -c},
                                          {12.0, -c, -c},
                                          {6.0, -c, 0.0},
                                          {16.0, 0.0, 0.0}});
    }
    case PathKind::Corner:
    case PathKind::CornerConvex: {
      // Corner: Γ turns across the robot's way (left for a structure on the
      // right), the case of the paper's Fig. 3 where the front can touch it.
      // CornerConvex: Γ turns towards the structure's side (around a box).
      const double radius = o.radius;
      const bool left_turn = (structure_side == Side::Right) == (kind == PathKind::Corner);
      const double sign = left_turn ? 1.0 : -1.0;
      const double c = sign / radius;
      const double clothoid = 0.5 * radius;  // each turns 0.25 rad
      const double arc = (kPi / 2 - 0.5) * radius;
      return Path2::from_segments(start, {{16.0, 0.0, 0.0},
                                          {clothoid, 0.0, c},
                                          {arc, c, c},
                                          {clothoid, c, 0.0},
                                          {25.0, 0.0, 0.0}});
    }
  }
  throw std::invalid_argument("reference_path: unknown kind");
}

namespace {

// Smallest signed distance of the footprint corners (front at L1, rear axle,
// ±T) to Γ, counted positive on the robot's side of the structure.
double footprint_clearance(const Path2& path, const Pose2& pose, const control::Geometry& g,
                           Side side, double s_hint) {
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  double clearance = std::numeric_limits<double>::infinity();
  for (double fx : {0.0, g.front_length}) {
    for (double fy : {-g.half_track, g.half_track}) {
      const Pose2 corner{pose.x + c * fx - s * fy, pose.y + s * fx + c * fy, pose.yaw};
      const double y = path.project(corner, s_hint, 8.0).state.y;
      clearance = std::min(clearance, side == Side::Right ? y : -y);
    }
  }
  return clearance;
}

}  // namespace

std::vector<LoopSample> run_closed_loop(const Path2& path, const RobotModel& model,
                                        const RobotSimConfig& sim, const ClosedLoopOptions& o) {
  control::Controller controller(model.controller);
  const Pose2 start = path.pose_at(o.s0, o.y0, o.theta0);
  RobotSimulator robot(sim, start);
  const double dt = 1.0 / o.control_rate;
  std::vector<LoopSample> log;
  double s_hint = o.s0;
  while (robot.time() < o.max_time) {
    const Projection proj = path.project(robot.pose(), s_hint);
    s_hint = proj.state.s;
    if (!proj.inside || proj.state.s > path.length() - o.end_margin) break;
    if (std::abs(proj.state.y) > 50.0) break;  // diverged: let the test see it
    LoopSample sample;
    sample.t = robot.time();
    sample.truth = proj.state;
    sample.pose = robot.pose();
    sample.clearance = footprint_clearance(path, robot.pose(), model.controller.geometry,
                                           controller.side(), s_hint);
    const control::StepResult r = controller.step(proj.state, robot.actuators(), dt);
    sample.command = r.command;
    sample.diagnostics = r.diagnostics;
    robot.advance(r.command, dt);
    sample.actual = robot.actuators();
    log.push_back(sample);
  }
  return log;
}

}  // namespace edgetrack::data

namespace edgetrack::data {

Convergence convergence(const std::vector<LoopSample>& log, double y_d, double steady_from) {
  Convergence c;
  if (log.empty()) return c;
  const double s0 = log.front().truth.s;
  c.initial_error = log.front().truth.y - y_d;
  const double band = 0.05 * std::abs(c.initial_error);
  const double sign = c.initial_error >= 0.0 ? 1.0 : -1.0;
  std::size_t last_outside = 0;
  double sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double e = log[i].truth.y - y_d;
    if (std::abs(e) > band) last_outside = i;
    c.overshoot = std::max(c.overshoot, -sign * e);
    if (log[i].truth.s - s0 >= steady_from) {
      sum2 += e * e;
      ++n;
      c.steady_max = std::max(c.steady_max, std::abs(e));
    }
  }
  c.settled = last_outside + 1 < log.size();
  const std::size_t k = std::min(last_outside + 1, log.size() - 1);
  c.settling_distance = log[k].truth.s - s0;
  c.steady_rms = n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
  return c;
}

}  // namespace edgetrack::data
