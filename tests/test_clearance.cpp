// The footprint-to-obstacle clearance that `edgetrack bench` reports for the
// indoor course ("no collision"): known distances to a box and a post.
#include <gtest/gtest.h>

#include <cmath>

#include "common/clearance.hpp"
#include "common/footprint.hpp"

namespace edgetrack::apps {
namespace {

data::World one(data::Primitive p) {
  data::World w;
  w.primitives.push_back(p);
  return w;
}

data::Primitive box(double cx, double cy, double hx, double hy) {
  data::Primitive p;
  p.kind = data::ShapeKind::Box;
  p.a = {cx, cy, 0.0};
  p.b = {cx, cy, 1.0};
  p.half = {hx, hy, 0.0};
  return p;
}

control::Geometry geometry() {
  control::Geometry g;
  g.wheelbase = 0.6;
  g.half_track = 0.25;
  g.front_length = 0.5;
  return g;
}

TEST(Footprint, SkidSteerReachesHalfTheWheelbaseBehind) {
  const auto c = footprint_corners(control::RobotKind::SkidSteer, geometry(), {1.0, 2.0, 0.0});
  EXPECT_NEAR(c[0].x(), 0.7, 1e-12);  // rear left
  EXPECT_NEAR(c[0].y(), 2.25, 1e-12);
  EXPECT_NEAR(c[2].x(), 1.5, 1e-12);  // front right
  EXPECT_NEAR(c[2].y(), 1.75, 1e-12);
}

TEST(Clearance, BoxBesideTheRobot) {
  // A wall whose near face is at y = -1: the right side of the footprint is at -0.25.
  const auto w = one(box(0.0, -2.0, 5.0, 1.0));
  const Clearance c = footprint_clearance(w, control::RobotKind::SkidSteer, geometry(), {0.0, 0.0, 0.0});
  EXPECT_NEAR(c.distance, 0.75, 1e-9);
  EXPECT_EQ(c.primitive, 0);
}

TEST(Clearance, RotatedRobotUsesItsCorner) {
  // Heading 90° (north): the front corners are at y = 0.5; a wall face at y = 1.
  const auto w = one(box(0.0, 2.0, 5.0, 1.0));
  const Clearance c =
      footprint_clearance(w, control::RobotKind::SkidSteer, geometry(), {0.0, 0.0, std::acos(-1.0) / 2});
  EXPECT_NEAR(c.distance, 0.5, 1e-9);
}

TEST(Clearance, OverlapIsNegative) {
  // The front 0.1 m of the footprint (x from 0.4 to 0.5) inside a box starting at x = 0.4.
  const auto w = one(box(1.4, 0.0, 1.0, 1.0));
  const Clearance c = footprint_clearance(w, control::RobotKind::SkidSteer, geometry(), {0.0, 0.0, 0.0});
  EXPECT_NEAR(c.distance, -0.1, 1e-9);
}

TEST(Clearance, PostAheadOfTheFront) {
  data::Primitive post;
  post.kind = data::ShapeKind::Cylinder;
  post.a = {2.0, 0.0, 0.0};
  post.radius = 0.1;
  const Clearance c = footprint_clearance(one(post), control::RobotKind::SkidSteer, geometry(), {0.0, 0.0, 0.0});
  EXPECT_NEAR(c.distance, 2.0 - 0.5 - 0.1, 1e-9);
}

TEST(Clearance, MediaAndFarObstaclesDoNotCount) {
  data::Primitive canopy = box(0.0, 0.0, 1.0, 1.0);
  canopy.extinction = 2.0;
  EXPECT_EQ(footprint_clearance(one(canopy), control::RobotKind::SkidSteer, geometry(), {}).primitive, -1);
  const auto far = one(box(50.0, 0.0, 1.0, 1.0));
  EXPECT_TRUE(std::isinf(footprint_clearance(far, control::RobotKind::SkidSteer, geometry(), {}).distance));
}

}  // namespace
}  // namespace edgetrack::apps
