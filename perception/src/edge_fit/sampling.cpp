// Arc-length resampling and constant-curvature end extensions.
#include "sampling.hpp"

#include <algorithm>
#include <cmath>

namespace edgetrack::perception::detail {
namespace {

// Point at signed arc length t on the circle through p with heading h and
// curvature c (the line when c ~ 0).
Eigen::Vector2d on_circle(const Eigen::Vector2d& p, double h, double c, double t) {
  if (std::abs(c * t) < 1e-9) return p + t * Eigen::Vector2d(std::cos(h), std::sin(h));
  return p +
         Eigen::Vector2d(std::sin(h + c * t) - std::sin(h), std::cos(h) - std::cos(h + c * t)) / c;
}

}  // namespace

Samples sample_arc_length(const CubicSpline2& spline, double ua, double ub, double step) {
  Samples out;
  // Table s(u) on a grid of ~0.2 m, Simpson per cell (|r'| is smooth on the
  // knot scale, so the error is far below a micrometre); u(s) by linear
  // interpolation, whose error is tangential and ~1e-5 m.
  const int n = std::max(4, static_cast<int>(std::ceil((ub - ua) / std::max(step, 0.2))));
  const double du = (ub - ua) / n;
  std::vector<double> u(n + 1), s(n + 1, 0.0);
  Eigen::Vector2d d1;
  auto speed = [&](double x) {
    spline.eval(x, nullptr, &d1);
    return d1.norm();
  };
  double v0 = speed(ua);
  u[0] = ua;
  for (int k = 0; k < n; ++k) {
    const double a = ua + k * du;
    const double v1 = speed(a + du);
    s[k + 1] = s[k] + du / 6.0 * (v0 + 4.0 * speed(a + 0.5 * du) + v1);
    u[k + 1] = a + du;
    v0 = v1;
  }
  const double total = s[n];
  const int m = std::max(1, static_cast<int>(std::ceil(total / step - 1e-9)));
  out.points.reserve(m + 1);
  out.headings.reserve(m + 1);
  out.curvatures.reserve(m + 1);
  int k = 0;
  for (int j = 0; j <= m; ++j) {
    const double target = std::min(total, j * total / m);
    while (k + 1 < n && s[k + 1] < target) ++k;
    const double t = s[k + 1] > s[k] ? (target - s[k]) / (s[k + 1] - s[k]) : 0.0;
    const double uj = u[k] + std::clamp(t, 0.0, 1.0) * du;
    Eigen::Vector2d r, dd1, dd2;
    spline.eval(uj, &r, &dd1, &dd2);
    const double v = dd1.norm();
    out.points.push_back(r);
    out.headings.push_back(std::atan2(dd1.y(), dd1.x()));
    out.curvatures.push_back(v > 1e-12 ? (dd1.x() * dd2.y() - dd1.y() * dd2.x()) / (v * v * v)
                                       : 0.0);
  }
  return out;
}

std::size_t extend_ends(Samples* s, double length, double step) {
  if (!(length > 0.0) || s->points.empty()) return 0;
  const int n = std::max(1, static_cast<int>(std::ceil(length / step - 1e-9)));
  const double ds = length / n;
  Samples head;
  const Eigen::Vector2d p0 = s->points.front();
  const double h0 = s->headings.front(), c0 = s->curvatures.front();
  for (int k = n; k >= 1; --k) {
    const double t = -k * ds;
    head.points.push_back(on_circle(p0, h0, c0, t));
    head.headings.push_back(h0 + c0 * t);
    head.curvatures.push_back(c0);
  }
  const Eigen::Vector2d p1 = s->points.back();
  const double h1 = s->headings.back(), c1 = s->curvatures.back();
  for (int k = 1; k <= n; ++k) {
    const double t = k * ds;
    s->points.push_back(on_circle(p1, h1, c1, t));
    s->headings.push_back(h1 + c1 * t);
    s->curvatures.push_back(c1);
  }
  s->points.insert(s->points.begin(), head.points.begin(), head.points.end());
  s->headings.insert(s->headings.begin(), head.headings.begin(), head.headings.end());
  s->curvatures.insert(s->curvatures.begin(), head.curvatures.begin(), head.curvatures.end());
  return static_cast<std::size_t>(n);
}

}  // namespace edgetrack::perception::detail
