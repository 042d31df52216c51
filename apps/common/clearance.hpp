#pragma once
// How close the robot's footprint comes to the world's solid obstacles: the
// closed-loop "no collision" check of `edgetrack bench`. Planar: every solid
// box (walls, boxes, doors) and vertical cylinder (trunks, posts, shelf legs)
// that reaches below max_height counts; media (canopy, grass) and branches do
// not.
#include "edgetrack/control/config.hpp"
#include "edgetrack/data/path.hpp"
#include "edgetrack/data/world.hpp"

namespace edgetrack::apps {

struct Clearance {
  double distance = 0.0;  // m; < 0: the footprint overlaps an obstacle by that much
  int primitive = -1;     // index into World::primitives; -1: none within reach
};

// Signed distance from the footprint (footprint_corners) at `pose` (world) to
// the nearest solid obstacle within `reach` m of the reference point; +inf
// (primitive -1) when there is none.
Clearance footprint_clearance(const data::World& world, control::RobotKind kind, const control::Geometry& g,
                              const data::Pose2& pose, double reach = 6.0, double max_height = 1.0);

}  // namespace edgetrack::apps
