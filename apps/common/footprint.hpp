#pragma once
// The robot's footprint as the apps draw it and check it for collisions: a
// rectangle from `back` behind the reference point to L1 ahead, ±T wide
// (Eq. (25) protects the front corners; the rear part is for pictures and
// clearance only).
#include <array>

#include <Eigen/Core>

#include "edgetrack/control/config.hpp"
#include "edgetrack/data/path.hpp"

namespace edgetrack::apps {

// Corners in the frame of `pose`'s parent: rear left, front left, front
// right, rear right. Skid-steer: the reference point is the centre, so the
// body reaches wheelbase/2 behind it; car/4WS: 0.3 m behind the rear axle.
// How far the body reaches behind the reference point.
double footprint_back(control::RobotKind kind, const control::Geometry& g);

std::array<Eigen::Vector2d, 4> footprint_corners(control::RobotKind kind, const control::Geometry& g,
                                                 const data::Pose2& pose);

}  // namespace edgetrack::apps
