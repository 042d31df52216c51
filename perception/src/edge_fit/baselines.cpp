// The two baselines of the comparison: the paper's global quadratic (poly2)
// and a single RANSAC line. Same output type as fit_edge_curve.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/linear_least_squares_fitting_2.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "edgetrack/perception/edge_fit.hpp"

namespace edgetrack::perception {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;

EdgeFit invalid(std::string reason) {
  EdgeFit f;
  f.reason = std::move(reason);
  return f;
}

std::vector<Eigen::Vector2d> finite_points(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    if (p.allFinite()) out.push_back(p);
  }
  return out;
}

void check_common(const EdgeFitConfig& c) {
  if (!(c.sample_step > 0.0))
    throw std::invalid_argument("EdgeFitConfig: bad sample_step (must be > 0)");
  if (!(c.extrapolate >= 0.0))
    throw std::invalid_argument("EdgeFitConfig: bad extrapolate (must be >= 0)");
}

}  // namespace

EdgeFit fit_poly2(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot,
                  const EdgeFitConfig& config) {
  check_common(config);
  const std::vector<Eigen::Vector2d> pts = finite_points(points);
  const int need = std::max(3, config.min_points);
  if (static_cast<int>(pts.size()) < need) return invalid("too few points for poly2");
  const double cy = std::cos(robot.yaw), sy = std::sin(robot.yaw);
  const Eigen::Vector2d origin(robot.x, robot.y);
  // Robot frame (x forward, y left). x is scaled by its spread before the
  // least squares so the 3x3 problem stays well conditioned.
  const Eigen::Index n = static_cast<Eigen::Index>(pts.size());
  Eigen::VectorXd x(n), y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d d = pts[static_cast<std::size_t>(i)] - origin;
    x(i) = cy * d.x() + sy * d.y();
    y(i) = -sy * d.x() + cy * d.y();
  }
  const double xmin = x.minCoeff(), xmax = x.maxCoeff();
  const double xs = std::max(1e-9, 0.5 * (xmax - xmin));
  if (!(xmax - xmin > 2.0 * config.knot_spacing)) {
    return invalid("degenerate: points span less than two knots in x");
  }
  Eigen::MatrixXd a(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = x(i) / xs;
    a.row(i) << 1.0, t, t * t;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 3) return invalid("degenerate: fewer than 3 distinct x");
  const Eigen::Vector3d k = qr.solve(y);
  // y = c0 + c1 x + c2 x^2 in metres.
  const double c0 = k(0), c1 = k(1) / xs, c2 = k(2) / (xs * xs);
  std::vector<Eigen::Vector2d> p;
  std::vector<double> h, c;
  const double x0 = std::min(xmin, 0.0) - config.extrapolate;
  const double x1 = xmax + config.extrapolate;
  for (double xi = x0;;) {
    const double yi = c0 + c1 * xi + c2 * xi * xi;
    const double slope = c1 + 2.0 * c2 * xi;
    const double q = 1.0 + slope * slope;
    p.emplace_back(robot.x + cy * xi - sy * yi, robot.y + sy * xi + cy * yi);
    h.push_back(robot.yaw + std::atan(slope));
    c.push_back(2.0 * c2 / (q * std::sqrt(q)));
    if (xi >= x1) break;
    // About sample_step of arc; at most 20000 samples where the parabola is
    // nearly perpendicular to the robot (a bad fit, but a bounded one).
    xi = std::min(x1, xi + std::max(config.sample_step / std::sqrt(q), (x1 - x0) / 20000.0));
  }
  EdgeFit out;
  out.curve = data::Path2::from_samples(p, h, c);
  double ss = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = y(i) - (c0 + c1 * x(i) + c2 * x(i) * x(i));
    ss += r * r;
  }
  out.valid = true;
  out.rms_residual = std::sqrt(ss / static_cast<double>(n));
  out.points_used = pts.size();
  auto s_at = [&](double xi) {
    const double yi = c0 + c1 * xi + c2 * xi * xi;
    return out.curve.project({robot.x + cy * xi - sy * yi, robot.y + sy * xi + cy * yi, robot.yaw})
        .state.s;
  };
  out.first_s = s_at(xmin);
  out.last_s = s_at(xmax);
  return out;
}

EdgeFit fit_line(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot,
                 double inlier_threshold, const EdgeFitConfig& config) {
  check_common(config);
  if (!(inlier_threshold > 0.0))
    throw std::invalid_argument("fit_line: inlier_threshold must be > 0");
  const std::vector<Eigen::Vector2d> pts = finite_points(points);
  const std::size_t n = pts.size();
  if (static_cast<int>(n) < std::max(2, config.min_points))
    return invalid("too few points for a line");
  // RANSAC (Fischler & Bolles 1981) scored MSAC-style (Torr & Zisserman
  // 2000): inliers count, ties broken by the truncated squared error. Every
  // pair when there are few (deterministic and exhaustive), else 400 pairs
  // from a fixed seed (outlier fraction 50 %: miss probability < 1e-40).
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (n * (n - 1) / 2 <= 400) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
  } else {
    std::mt19937 rng(42u);
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    while (pairs.size() < 400) {
      const std::size_t i = pick(rng), j = pick(rng);
      if (i != j) pairs.emplace_back(i, j);
    }
  }
  const double t2 = inlier_threshold * inlier_threshold;
  std::size_t best_count = 0;
  double best_cost = 0.0;
  Eigen::Vector2d best_p = Eigen::Vector2d::Zero(), best_n = Eigen::Vector2d::Zero();
  for (const auto& [i, j] : pairs) {
    const Eigen::Vector2d d = pts[j] - pts[i];
    if (d.norm() < 1e-9) continue;
    const Eigen::Vector2d nrm = Eigen::Vector2d(-d.y(), d.x()).normalized();
    std::size_t count = 0;
    double cost = 0.0;
    for (const auto& q : pts) {
      const double e2 = std::pow(nrm.dot(q - pts[i]), 2);
      if (e2 <= t2) ++count;
      cost += std::min(e2, t2);
    }
    if (count > best_count || (count == best_count && cost < best_cost)) {
      best_count = count;
      best_cost = cost;
      best_p = pts[i];
      best_n = nrm;
    }
  }
  if (best_count < 2) return invalid("degenerate: all points identical");
  std::vector<Kernel::Point_2> in;
  for (const auto& q : pts) {
    if (std::abs(best_n.dot(q - best_p)) <= inlier_threshold) in.emplace_back(q.x(), q.y());
  }
  Kernel::Line_2 line;
  Kernel::Point_2 centroid;
  CGAL::linear_least_squares_fitting_2(in.begin(), in.end(), line, centroid,
                                       CGAL::Dimension_tag<0>());
  Eigen::Vector2d dir(line.to_vector().x(), line.to_vector().y());
  const Eigen::Vector2d ctr(centroid.x(), centroid.y());
  if (!dir.allFinite() || dir.norm() < 1e-12 || !ctr.allFinite())
    return invalid("degenerate line fit");
  dir.normalize();
  if (dir.dot(Eigen::Vector2d(std::cos(robot.yaw), std::sin(robot.yaw))) < 0.0) dir = -dir;
  double tmin = (Eigen::Vector2d(robot.x, robot.y) - ctr).dot(dir), tmax = tmin;
  double ss = 0.0;
  for (const auto& q : in) {
    const Eigen::Vector2d v(q.x() - ctr.x(), q.y() - ctr.y());
    tmin = std::min(tmin, v.dot(dir));
    tmax = std::max(tmax, v.dot(dir));
    ss += std::pow(v.x() * dir.y() - v.y() * dir.x(), 2);
  }
  tmin -= config.extrapolate;
  tmax += config.extrapolate;
  const int m = std::max(1, static_cast<int>(std::ceil((tmax - tmin) / config.sample_step)));
  std::vector<Eigen::Vector2d> p;
  const double heading = std::atan2(dir.y(), dir.x());
  for (int k = 0; k <= m; ++k) p.push_back(ctr + (tmin + (tmax - tmin) * k / m) * dir);
  EdgeFit out;
  out.curve = data::Path2::from_samples(p, std::vector<double>(p.size(), heading),
                                        std::vector<double>(p.size(), 0.0));
  out.valid = true;
  out.points_used = in.size();
  out.rms_residual = std::sqrt(ss / static_cast<double>(in.size()));
  out.first_s = config.extrapolate;
  out.last_s = out.curve.length() - config.extrapolate;
  return out;
}

}  // namespace edgetrack::perception
