// Ray-primitive intersections. Each returns the interval where the ray is
// inside the (convex) shape, t in metres along a unit direction.
#include <algorithm>
#include <cmath>
#include <limits>

#include "edgetrack/data/raycaster.hpp"

namespace edgetrack::data {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab of a 1D coordinate: where lo <= o + t d <= hi.
bool slab(double o, double d, double lo, double hi, double& t0, double& t1) {
  if (std::abs(d) < 1e-12) return o >= lo && o <= hi;
  double a = (lo - o) / d;
  double b = (hi - o) / d;
  if (a > b) std::swap(a, b);
  t0 = std::max(t0, a);
  t1 = std::min(t1, b);
  return t0 <= t1;
}

std::optional<Interval> cylinder(const Primitive& p, const Eigen::Vector3d& o,
                                 const Eigen::Vector3d& d) {
  double t0 = -kInf, t1 = kInf;
  const double ox = o.x() - p.a.x(), oy = o.y() - p.a.y();
  const double A = d.x() * d.x() + d.y() * d.y();
  const double C = ox * ox + oy * oy - p.radius * p.radius;
  if (A < 1e-12) {
    if (C > 0.0) return std::nullopt;
  } else {
    const double B = ox * d.x() + oy * d.y();
    const double disc = B * B - A * C;
    if (disc < 0.0) return std::nullopt;
    const double q = std::sqrt(disc);
    t0 = (-B - q) / A;
    t1 = (-B + q) / A;
  }
  if (!slab(o.z(), d.z(), p.a.z(), p.b.z(), t0, t1)) return std::nullopt;
  return Interval{t0, t1};
}

std::optional<Interval> box(const Primitive& p, const Eigen::Vector3d& o,
                            const Eigen::Vector3d& d) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const double rx = o.x() - p.a.x(), ry = o.y() - p.a.y();
  const double lox = c * rx + s * ry, loy = -s * rx + c * ry;  // origin in the box frame
  const double ldx = c * d.x() + s * d.y(), ldy = -s * d.x() + c * d.y();
  double t0 = -kInf, t1 = kInf;
  if (!slab(lox, ldx, -p.half.x(), p.half.x(), t0, t1)) return std::nullopt;
  if (!slab(loy, ldy, -p.half.y(), p.half.y(), t0, t1)) return std::nullopt;
  if (!slab(o.z(), d.z(), p.a.z(), p.b.z(), t0, t1)) return std::nullopt;
  return Interval{t0, t1};
}

std::optional<Interval> ellipsoid(const Primitive& p, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d) {
  const Eigen::Vector3d oo = (o - p.a).cwiseQuotient(p.half);
  const Eigen::Vector3d dd = d.cwiseQuotient(p.half);
  const double A = dd.squaredNorm();
  const double B = oo.dot(dd);
  const double C = oo.squaredNorm() - 1.0;
  const double disc = B * B - A * C;
  if (disc < 0.0) return std::nullopt;
  const double q = std::sqrt(disc);
  return Interval{(-B - q) / A, (-B + q) / A};
}

// Capsule = swept sphere along a-b (I. Quilez's closed form). Only the entry
// matters for a solid; the exit is reported equal to the entry.
std::optional<Interval> capsule(const Primitive& p, const Eigen::Vector3d& o,
                                const Eigen::Vector3d& d) {
  const Eigen::Vector3d ba = p.b - p.a, oa = o - p.a;
  const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa);
  const double rdoa = d.dot(oa), oaoa = oa.dot(oa);
  const double r2 = p.radius * p.radius;
  const double a = baba - bard * bard;
  const double b = baba * rdoa - baoa * bard;
  const double c = baba * oaoa - baoa * baoa - r2 * baba;
  if (a < 1e-12) {  // parallel to the axis: only the end spheres can be met first
    std::optional<Interval> best;
    for (const Eigen::Vector3d& e : {oa, Eigen::Vector3d(o - p.b)}) {
      const double bb = d.dot(e), h = bb * bb - (e.dot(e) - r2);
      if (h < 0.0) continue;
      const double t = -bb - std::sqrt(h);
      if (!best || t < best->t_in) best = Interval{t, t};
    }
    return best;
  }
  const double h = b * b - a * c;
  if (h < 0.0) return std::nullopt;  // misses the infinite cylinder
  const double t = (-b - std::sqrt(h)) / a;
  const double y = baoa + t * bard;
  if (y > 0.0 && y < baba) return Interval{t, t};
  const Eigen::Vector3d e = y <= 0.0 ? oa : Eigen::Vector3d(o - p.b);
  const double bb = d.dot(e), hc = bb * bb - (e.dot(e) - r2);
  if (hc < 0.0) return std::nullopt;
  const double tc = -bb - std::sqrt(hc);
  return Interval{tc, tc};
}

}  // namespace

std::optional<Interval> intersect(const Primitive& p, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d) {
  switch (p.kind) {
    case ShapeKind::Cylinder:
      return cylinder(p, o, d);
    case ShapeKind::Box:
      return box(p, o, d);
    case ShapeKind::Ellipsoid:
      return ellipsoid(p, o, d);
    case ShapeKind::Capsule:
      return capsule(p, o, d);
  }
  return std::nullopt;
}

}  // namespace edgetrack::data
