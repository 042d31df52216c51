#pragma once
// Analytic reference paths and the closed loop controller + kinematic robot
// on them. The Frenet state always comes from projecting the simulated pose on
// the path (never from integrating Eq. (2)), so the tests are not circular.
#include <string>
#include <vector>

#include "edgetrack/control/controller.hpp"
#include "edgetrack/data/path.hpp"
#include "edgetrack/data/robot_presets.hpp"

namespace edgetrack::data {

enum class PathKind { Straight, Circle, SCurve, Corner, CornerConvex };
PathKind path_kind_from_string(const std::string& name);  // throws std::invalid_argument

struct PathOptions {
  double radius = 20.0;  // m: circle radius, S-curve lobes, corner arc
  double length = 60.0;  // m: total length (straight, circle)
  int turn = +1;         // circle: +1 turns left, -1 right
};

// straight: a line; circle: constant curvature; scurve: clothoid in, left arc,
// clothoid reversal, right arc, clothoid out.
// corner: a 90° turn across the robot's way (the structure closes in ahead of
// the robot, as the inside corner of a room: the paper's Fig. 3);
// corner-convex: a 90° turn towards the structure's side (around a box).
// Both have clothoid entry and exit between two straights.
Path2 reference_path(PathKind kind, control::Side structure_side, const PathOptions& options = {});

struct ClosedLoopOptions {
  double y0 = 0.0;            // m, initial lateral offset (signed)
  double theta0 = 0.0;        // rad, initial heading error
  double s0 = 2.0;            // m, start along the path
  double control_rate = 50.0; // Hz (the LiDAR rate)
  double max_time = 300.0;    // s
  double end_margin = 3.0;    // m, stop this far before the path's end
};

struct LoopSample {
  double t = 0.0;
  control::FrenetState truth{};    // of the reference point, from projection
  control::Command command{};
  control::Command actual{};       // actuator state after the lags
  control::Diagnostics diagnostics{};
  Pose2 pose{};                    // world
  double clearance = 0.0;          // m, min distance of the footprint corners to Γ on the
                                   // robot's side (< 0: a corner crossed the structure)
};

std::vector<LoopSample> run_closed_loop(const Path2& path, const RobotModel& model,
                                        const RobotSimConfig& sim, const ClosedLoopOptions& options);

}  // namespace edgetrack::data

namespace edgetrack::data {

struct Convergence {
  double initial_error = 0.0;      // e_y at the start, m
  double settling_distance = 0.0;  // m along s until |e_y| stays within 5 % of |e_y(0)|
  double overshoot = 0.0;          // m, largest excursion past 0 (on the other side)
  double steady_rms = 0.0;         // m, RMS of e_y over s >= steady_from
  double steady_max = 0.0;         // m, max |e_y| over s >= steady_from
  bool settled = false;
};

// e_y = truth.y - y_d along the log. steady_from: arc length (from the start)
// after which the steady-state figures are taken.
Convergence convergence(const std::vector<LoopSample>& log, double y_d, double steady_from);

}  // namespace edgetrack::data
