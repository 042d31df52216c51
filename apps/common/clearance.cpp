#include "common/clearance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "common/footprint.hpp"

namespace edgetrack::apps {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;  // convex, in order

double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double point_polygon_boundary(const Eigen::Vector2d& p, const Polygon& poly) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) d = std::min(d, point_segment(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

bool inside(const Eigen::Vector2d& p, const Polygon& poly) {
  int sign = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
    const Eigen::Vector2d q = p - poly[i];
    const double cross = e.x() * q.y() - e.y() * q.x();
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

// Separating axes: the smallest overlap over the edge normals is the
// penetration depth; a negative one means the polygons are apart, and then
// the exact distance is the closest vertex-edge pair.
double polygon_distance(const Polygon& a, const Polygon& b) {
  double min_overlap = std::numeric_limits<double>::infinity();
  for (const Polygon* p : {&a, &b}) {
    for (std::size_t i = 0; i < p->size(); ++i) {
      const Eigen::Vector2d e = (*p)[(i + 1) % p->size()] - (*p)[i];
      const Eigen::Vector2d n = Eigen::Vector2d(-e.y(), e.x()).normalized();
      double a0 = 1e18, a1 = -1e18, b0 = 1e18, b1 = -1e18;
      for (const auto& v : a) { a0 = std::min(a0, n.dot(v)); a1 = std::max(a1, n.dot(v)); }
      for (const auto& v : b) { b0 = std::min(b0, n.dot(v)); b1 = std::max(b1, n.dot(v)); }
      min_overlap = std::min(min_overlap, std::min(a1, b1) - std::max(a0, b0));
    }
  }
  if (min_overlap >= 0.0) return -min_overlap;
  double d = std::numeric_limits<double>::infinity();
  for (const auto& v : a) d = std::min(d, point_polygon_boundary(v, b));
  for (const auto& v : b) d = std::min(d, point_polygon_boundary(v, a));
  return d;
}

Polygon box_polygon(const data::Primitive& p) {
  const Eigen::Vector2d c = p.a.head<2>();
  const Eigen::Vector2d u(std::cos(p.yaw), std::sin(p.yaw)), w(-u.y(), u.x());
  const double hx = p.half.x(), hy = p.half.y();
  return {c - hx * u - hy * w, c + hx * u - hy * w, c + hx * u + hy * w, c - hx * u + hy * w};
}

}  // namespace

Clearance footprint_clearance(const data::World& world, control::RobotKind kind, const control::Geometry& g,
                              const data::Pose2& pose, double reach, double max_height) {
  const auto corners = footprint_corners(kind, g, pose);
  const Polygon fp(corners.begin(), corners.end());
  const Eigen::Vector2d ref(pose.x, pose.y);
  Clearance best{std::numeric_limits<double>::infinity(), -1};
  for (std::size_t i = 0; i < world.primitives.size(); ++i) {
    const data::Primitive& p = world.primitives[i];
    if (p.extinction > 0.0 || p.a.z() > max_height) continue;
    double d = 0.0;
    if (p.kind == data::ShapeKind::Cylinder) {
      const Eigen::Vector2d c = p.a.head<2>();
      if ((c - ref).norm() - p.radius > reach) continue;
      const double b = point_polygon_boundary(c, fp);
      d = inside(c, fp) ? -(b + p.radius) : b - p.radius;
    } else if (p.kind == data::ShapeKind::Box) {
      const Polygon box = box_polygon(p);
      // Long walls: a far centre does not mean a far wall.
      if ((p.a.head<2>() - ref).norm() - p.half.head<2>().norm() > reach) continue;
      d = polygon_distance(fp, box);
    } else {
      continue;  // capsules (branches) and ellipsoids (foliage) are soft
    }
    if (d < best.distance) best = {d, static_cast<int>(i)};
  }
  return best;
}

}  // namespace edgetrack::apps
