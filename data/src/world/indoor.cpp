// The paper's indoor course (Deremetz et al. 2019, section 5.2, Fig. 6a/8/9):
// the robot follows a box on its right, then a box on its left (the switch
// happens about 1 m after the start, as in Fig. 9), then a large door in a
// block whose corner it rounds (points B and C: near-90° turns), then shelf
// legs on a circle (C to D). Walls close the room. Γ is the near surface of
// each structure (for the legs: the circle through their centres).
#include <cmath>
#include <random>

#include "edgetrack/data/worlds.hpp"

namespace edgetrack::data {
namespace {

constexpr double kPi = 3.14159265358979323846;

Primitive box(Material m, double x0, double x1, double y0, double y1, double h) {
  Primitive p;
  p.kind = ShapeKind::Box;
  p.material = m;
  p.a = {0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0};
  p.b = {p.a.x(), p.a.y(), h};
  p.half = {0.5 * (x1 - x0), 0.5 * (y1 - y0), 0.0};
  return p;
}

Primitive cylinder(Material m, double x, double y, double r, double h) {
  Primitive p;
  p.kind = ShapeKind::Cylinder;
  p.material = m;
  p.a = {x, y, 0.0};
  p.b = {x, y, h};
  p.radius = r;
  return p;
}

}  // namespace

World make_indoor_world(const IndoorConfig& cfg, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);  // placement tolerance, m
  World w;
  w.name = "indoor";
  w.description = "paper's indoor course: box right, box left, large door, shelf legs on a circle";
  const double yd = std::abs(cfg.y_d);
  const double R = cfg.shelf_radius;
  const double corner = 0.4;  // m, rounded corner of the door block (point C)

  // Structures (heights above the 2D scan plane; boxes 0.8 m like cartons).
  w.primitives.push_back(box(Material::Box, -2.0, 1.0, -1.8, -1.0, 0.8));  // box, right
  w.primitives.push_back(box(Material::Box, 1.0, 5.5, 1.0, 1.8, 0.8));     // box, left
  w.primitives.push_back(box(Material::Wall, 6.0, 6.8, -4.4, -1.0, 2.2));  // door block
  w.primitives.push_back(
      box(Material::Wall, 6.8, 9.8, -4.4, -1.02, 2.2));  // door leaf, recessed 2 cm
  w.primitives.push_back(box(Material::Wall, 9.8, 10.0, -4.4, -1.0, 2.2));
  w.primitives.push_back(box(Material::Wall, 10.0, 10.0 + corner, -4.4, -1.0 - corner, 2.2));
  w.primitives.push_back(cylinder(Material::Wall, 10.0, -1.0 - corner, corner, 2.2));
  const Eigen::Vector2d centre(10.4 - R, -5.4);
  for (int k = 0; k < cfg.shelf_legs; ++k) {
    const double a = -kPi * k / (cfg.shelf_legs - 1);  // clockwise from angle 0 to -pi
    w.primitives.push_back(cylinder(Material::Leg, centre.x() + R * std::cos(a) + jitter(rng),
                                    centre.y() + R * std::sin(a) + jitter(rng),
                                    0.5 * cfg.leg_diameter, 1.8));
  }
  w.primitives.push_back(box(Material::Wall, -4.0, 14.0, 3.5, 3.6, 2.5));  // room walls
  w.primitives.push_back(box(Material::Wall, -4.0, 14.0, -10.6, -10.5, 2.5));
  w.primitives.push_back(box(Material::Wall, -4.1, -4.0, -10.5, 3.5, 2.5));
  w.primitives.push_back(box(Material::Wall, 14.0, 14.1, -10.5, 3.5, 2.5));

  // Edge pieces, in driving order.
  const auto piece = [&](Pose2 start, std::vector<PathSegment> segs, control::Side side) {
    EdgePiece p;
    p.edge = Path2::from_segments(start, segs);
    p.side = side;
    p.y_d = side == control::Side::Right ? yd : -yd;
    w.pieces.push_back(std::move(p));
  };
  piece({-2.0, -1.0, 0.0}, {{3.0, 0.0, 0.0}}, control::Side::Right);
  piece({1.0, 1.0, 0.0}, {{4.5, 0.0, 0.0}}, control::Side::Left);
  const double kc = -1.0 / corner;
  piece({6.0, -1.0, 0.0}, {{4.0, 0.0, 0.0}, {corner * kPi / 2, kc, kc}, {3.0, 0.0, 0.0}},
        control::Side::Right);
  piece({10.4, -5.4, -kPi / 2}, {{R * kPi, -1.0 / R, -1.0 / R}}, control::Side::Right);

  // Route: each piece offset by its y_d, joined end to start.
  std::vector<Eigen::Vector2d> route;
  double dist = 0.0;
  for (EdgePiece& p : w.pieces) {
    for (double s = 0.0; s <= p.edge.length() + 1e-9; s += 0.02) {
      const Pose2 q = p.edge.pose_at(s, p.y_d);
      const Eigen::Vector2d v(q.x, q.y);
      if (!route.empty()) dist += (v - route.back()).norm();
      if (s == 0.0) {
        p.route_start = dist;
        p.s_offset = dist;  // dataset s follows the distance along the course
      }
      route.push_back(v);
    }
  }
  w.route = Path2::from_points(route);
  w.route_start = 2.0;  // x = 0: 1 m before the switch to the left box
  w.route_end = w.route.length() - 0.5;
  return w;
}

}  // namespace edgetrack::data
