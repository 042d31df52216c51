// Orchard / vineyard rows. Geometry follows what growers plant: trunks on a
// laid-out line with jittered spacing and gaps, trellis posts, canopy above
// the trunks, neighbour rows at the row spacing, grass and weeds below.
#include <algorithm>
#include <cmath>
#include <random>

#include "edgetrack/data/worlds.hpp"

namespace edgetrack::data {
namespace {

using Rng = std::mt19937_64;
constexpr double kPi = 3.14159265358979323846;

double uniform(Rng& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

Primitive vertical_cylinder(Material m, const Eigen::Vector2d& c, double r, double z0, double z1) {
  Primitive p;
  p.kind = ShapeKind::Cylinder;
  p.material = m;
  p.a = {c.x(), c.y(), z0};
  p.b = {c.x(), c.y(), z1};
  p.radius = r;
  return p;
}

struct RowBuilder {
  const RowWorldConfig& cfg;
  const Path2& line;  // the planting line (lead-in + shape + headland)
  double row_end;     // m along `line` where trees stop
  World& world;
  Rng& rng;
  double last_structure = 0.0;  // m along `line`: the followed row's last trunk or post

  // One tree (trunk, canopy, branches) at arc length s, lateral offset `off`;
  // branches reach towards `towards` (+1 left, -1 right of the line).
  void tree(double s, double off, double towards) {
    const Pose2 p = line.pose_at(s, off);
    const Eigen::Vector2d c(p.x, p.y);
    const double g = world.ground.height(c.x(), c.y());
    const double r = 0.5 * u(cfg.trunk_diameter_min, cfg.trunk_diameter_max);
    const double top = g + cfg.canopy_base + 0.5 * cfg.canopy_height;
    world.primitives.push_back(vertical_cylinder(Material::Trunk, c, r, g - 0.1, top));
    if (cfg.canopy_extinction > 0.0) {
      Primitive q;
      q.kind = ShapeKind::Ellipsoid;
      q.material = Material::Canopy;
      q.a = {c.x(), c.y(), g + cfg.canopy_base + 0.5 * cfg.canopy_height};
      q.half = {cfg.canopy_radius * u(0.8, 1.2), cfg.canopy_radius * u(0.8, 1.2),
                0.5 * cfg.canopy_height};
      q.extinction = cfg.canopy_extinction;
      world.primitives.push_back(q);
    }
    std::poisson_distribution<int> nb(std::max(cfg.branches_per_tree, 1e-9));
    const int n = cfg.branches_per_tree > 0.0 ? nb(rng) : 0;
    for (int k = 0; k < n; ++k) {
      // Leaves the trunk below the canopy, reaches out over the alley.
      const double z = g + u(0.45, std::max(0.5, cfg.canopy_base + 0.3));
      const double ang = p.yaw + towards * (0.5 * kPi) + u(-0.7, 0.7);
      const double len = u(0.3 * cfg.branch_length_max, cfg.branch_length_max);
      Primitive b;
      b.kind = ShapeKind::Capsule;
      b.material = Material::Branch;
      b.a = {c.x(), c.y(), z};
      b.b = {c.x() + len * std::cos(ang), c.y() + len * std::sin(ang), z + len * u(-0.1, 0.5)};
      b.radius = u(0.008, 0.025);
      world.primitives.push_back(b);
    }
  }
  double u(double a, double b) { return uniform(rng, a, b); }

  // followed: the row whose last trunk or post ends the ground truth.
  void row(double off, double towards, bool followed) {
    int index = 0;
    for (double s = 0.5 * cfg.spacing; s <= row_end + 1e-9; s += cfg.spacing, ++index) {
      const double sj = std::clamp(s + u(-cfg.spacing_jitter, cfg.spacing_jitter), 0.0, row_end);
      if (u(0.0, 1.0) >= cfg.missing_prob) {
        tree(sj, off, towards);
        if (followed) last_structure = std::max(last_structure, sj);
      }
      if (cfg.post_every > 0 && index % cfg.post_every == 0) {
        const double sp = std::min(s + 0.5 * cfg.spacing, row_end);
        if (followed) last_structure = std::max(last_structure, sp);
        const Pose2 p = line.pose_at(sp, off);
        const double g = world.ground.height(p.x, p.y);
        world.primitives.push_back(vertical_cylinder(
            Material::Post, {p.x, p.y}, 0.5 * cfg.post_diameter, g - 0.1, g + cfg.post_height));
      }
    }
  }

  void vegetation(double off) {
    constexpr double kBand = 2.0;  // m of grass per box: follows curved rows closely enough
    for (double s = 0.0; s < row_end && cfg.grass_height > 0.0; s += kBand) {
      const Pose2 p = line.pose_at(s + 0.5 * kBand, off);
      const double g = world.ground.height(p.x, p.y);
      Primitive q;
      q.kind = ShapeKind::Box;
      q.material = Material::Grass;
      q.a = {p.x, p.y, g - 0.1};
      q.b = {p.x, p.y, g + cfg.grass_height * u(0.6, 1.2)};
      q.half = {0.5 * kBand, 0.5 * cfg.grass_width, 0.0};
      q.yaw = p.yaw;
      q.extinction = cfg.grass_extinction;
      world.primitives.push_back(q);
    }
    std::poisson_distribution<int> nw(std::max(cfg.weeds_per_m * row_end, 1e-9));
    const int n = cfg.weeds_per_m > 0.0 ? nw(rng) : 0;
    for (int k = 0; k < n; ++k) {
      const Pose2 p = line.pose_at(u(0.0, row_end), off + u(-0.7, 0.7));
      const double g = world.ground.height(p.x, p.y);
      const double h = u(0.3, 0.8);
      Primitive q;
      q.kind = ShapeKind::Ellipsoid;
      q.material = Material::Grass;
      q.a = {p.x, p.y, g + 0.5 * h};
      q.half = {u(0.1, 0.25), u(0.1, 0.25), 0.5 * h};
      q.extinction = 8.0;
      world.primitives.push_back(q);
    }
  }
};

// The first `length` m of a chain of segments (a clothoid cut keeps its
// curvature rate).
std::vector<PathSegment> truncated(const std::vector<PathSegment>& segs, double length) {
  std::vector<PathSegment> out;
  double left = length;
  for (const PathSegment& g : segs) {
    if (left <= 1e-6) break;  // no sliver: two equal arc lengths would divide by zero
    if (g.length <= left + 1e-6) {
      out.push_back(g);
    } else {
      const double f = left / g.length;
      out.push_back({left, g.c_start, g.c_start + f * (g.c_end - g.c_start)});
    }
    left -= g.length;
  }
  return out;
}

}  // namespace

World make_row_world(const RowWorldConfig& cfg, unsigned seed, std::string name) {
  Rng rng(seed);
  World world;
  world.name = std::move(name);
  world.ground = cfg.ground;
  world.ground.seed = seed;

  std::vector<PathSegment> segs{{cfg.lead_in, 0.0, 0.0}};
  segs.insert(segs.end(), cfg.shape.begin(), cfg.shape.end());
  const std::vector<PathSegment> segs_row = segs;
  const Pose2 start{-cfg.lead_in, 0.0, 0.0};
  // m along the planter's line where trees may stand (the last one stands
  // up to a spacing and a missing tree before it).
  const double row_end = Path2::from_segments(start, segs).length();
  const double c_end = segs.back().c_end;
  segs.push_back({cfg.headland + 3.0, c_end, c_end});  // the route runs on past the end
  const Path2 line = Path2::from_segments(start, segs);

  RowBuilder b{cfg, line, row_end, world, rng};
  const double robot_dir = cfg.y_d > 0.0 ? 1.0 : -1.0;  // lateral sign of the robot
  b.row(0.0, robot_dir, true);
  b.vegetation(0.0);
  if (cfg.row_spacing > 0.0) {
    b.row(robot_dir * cfg.row_spacing, -robot_dir, false);
    b.vegetation(robot_dir * cfg.row_spacing);
    if (cfg.row_behind) b.row(-robot_dir * cfg.row_spacing, robot_dir, false);
  }

  std::vector<Eigen::Vector2d> route;
  for (double s = 0.0; s <= line.length(); s += 0.05) {
    const Pose2 p = line.pose_at(s, cfg.y_d);
    route.emplace_back(p.x, p.y);
  }
  world.route = Path2::from_points(route);
  // Route distances of the robot's start and of the row end (the route is
  // offset from Γ, so its arc length differs on curves).
  const auto on_route = [&](double s_line) {
    return world.route.project(line.pose_at(s_line, cfg.y_d)).state.s;
  };
  world.route_start = on_route(cfg.lead_in);
  const double route_row_end = on_route(row_end);
  world.route_end = cfg.headland > 0.0 ? world.route.length() - 3.0 : route_row_end - 2.0;
  world.route_end = std::max(world.route_start + 1.0, world.route_end);

  EdgePiece piece;
  // The structure ends at its last trunk or post, not where the planter's
  // line does (up to a tree spacing and a missing tree further): past it the
  // ground truth is empty, and "valid past the row end" is measured from it.
  // A row with nothing on it gets a 1 mm edge behind the start: no truth.
  piece.edge = Path2::from_segments(start, truncated(segs_row, std::max(b.last_structure, 1e-3)));
  piece.side = cfg.side;
  piece.y_d = cfg.y_d;
  world.pieces.push_back(std::move(piece));
  return world;
}

}  // namespace edgetrack::data
