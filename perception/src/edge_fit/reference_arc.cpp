// The reference arc of the smoothing spline: its geometry (eval, foot
// parameter, distance) and its estimate from the points (Kasa circle or
// least-squares line).
#include "reference_arc.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace edgetrack::perception::detail {

void BaseArc::eval(double u, Eigen::Vector2d* r, Eigen::Vector2d* d1, Eigen::Vector2d* d2) const {
  if (!active) {
    if (r) r->setZero();
    if (d1) d1->setZero();
    if (d2) d2->setZero();
    return;
  }
  const double t = u - u_ref;
  const double h = heading + curvature * t;
  const Eigen::Vector2d tangent(std::cos(h), std::sin(h));
  if (r) {
    if (std::abs(curvature * t) < 1e-9) {
      *r = p + t * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    } else {
      *r = p + Eigen::Vector2d(std::sin(h) - std::sin(heading), std::cos(heading) - std::cos(h)) /
                   curvature;
    }
  }
  if (d1) *d1 = tangent;
  if (d2) *d2 = curvature * Eigen::Vector2d(-tangent.y(), tangent.x());
}

double BaseArc::param(const Eigen::Vector2d& q) const {
  const Eigen::Vector2d t(std::cos(heading), std::sin(heading));
  if (std::abs(curvature) < 1e-9) return u_ref + (q - p).dot(t);
  const Eigen::Vector2d centre = p + Eigen::Vector2d(-t.y(), t.x()) / curvature;
  const Eigen::Vector2d a = p - centre, b = q - centre;
  return u_ref + std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)) / curvature;
}

double BaseArc::distance(const Eigen::Vector2d& q) const {
  const Eigen::Vector2d t(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d n(-t.y(), t.x());
  if (std::abs(curvature) < 1e-9) return std::abs((q - p).dot(n));
  return std::abs((q - (p + n / curvature)).norm() - 1.0 / std::abs(curvature));
}

// The reference arc: the algebraic least-squares circle of the inliers (Kasa
// 1976, on centred and scaled coordinates), or their least-squares line
// when the circle is degenerate or flatter than 1e-4 1/m. The arc keeps its
// exact geometry: it is anchored at the foot of the current curve's middle
// point and oriented by its heading, so an anchoring error is only a
// shift along the arc (a reparametrisation that the foot-point update
// absorbs), never a rotation of the geometry. Only the correction to it is
// penalised.
BaseArc reference_arc(const CubicSpline2& spline, double ua, double ub,
                      const std::vector<Eigen::Vector2d>& pts) {
  BaseArc base;
  const double um = 0.5 * (ua + ub);
  Eigen::Vector2d m, d;
  spline.eval(um, &m, &d);
  if (!(d.norm() > 1e-9) || !m.allFinite()) return base;
  const std::size_t n = pts.size();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : pts) mean += q;
  mean /= static_cast<double>(n);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& q : pts) cov += (q - mean) * (q - mean).transpose();
  const double scale = std::sqrt(cov.trace() / static_cast<double>(n));
  if (!(scale > 0.0)) return base;
  // x^2 + y^2 + B x + C y + D = 0 in least squares.
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd z(a.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const Eigen::Vector2d q = (pts[static_cast<std::size_t>(i)] - mean) / scale;
    a.row(i) << q.x(), q.y(), 1.0;
    z(i) = -q.squaredNorm();
  }
  const Eigen::Vector3d k = a.colPivHouseholderQr().solve(z);
  const double r2 = 0.25 * (k(0) * k(0) + k(1) * k(1)) - k(2);
  const double radius = scale * std::sqrt(std::max(r2, 0.0));
  base.u_ref = um;
  if (k.allFinite() && r2 > 0.0 && radius < 1e4) {
    const Eigen::Vector2d centre = mean - 0.5 * scale * Eigen::Vector2d(k(0), k(1));
    const Eigen::Vector2d radial = (m - centre).normalized();
    base.p = centre + radius * radial;
    Eigen::Vector2d t(-radial.y(), radial.x());  // counter-clockwise tangent: centre on the left
    base.curvature = 1.0 / radius;
    if (t.dot(d) < 0.0) {
      t = -t;
      base.curvature = -base.curvature;
    }
    base.heading = std::atan2(t.y(), t.x());
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    Eigen::Vector2d dir = eig.eigenvectors().col(1);
    if (dir.dot(d) < 0.0) dir = -dir;
    base.p = mean + (m - mean).dot(dir) * dir;
    base.heading = std::atan2(dir.y(), dir.x());
    base.curvature = 0.0;
  }
  base.active = base.p.allFinite() && std::isfinite(base.heading);
  return base;
}

}  // namespace edgetrack::perception::detail
