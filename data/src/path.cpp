#include "edgetrack/data/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "edgetrack/control/laws.hpp"

namespace edgetrack::data {

Path2 Path2::from_segments(const Pose2& start, const std::vector<PathSegment>& segments,
                           double step) {
  if (!(step > 0.0)) throw std::invalid_argument("Path2: step must be > 0");
  Path2 path;
  Eigen::Vector2d p(start.x, start.y);
  double h = start.yaw;
  double s = 0.0;
  path.s_.push_back(0.0);
  path.p_.push_back(p);
  path.heading_.push_back(h);
  path.curvature_.push_back(segments.empty() ? 0.0 : segments.front().c_start);
  for (const PathSegment& seg : segments) {
    if (!(seg.length > 0.0)) throw std::invalid_argument("Path2: segment length must be > 0");
    const int n = std::max(1, static_cast<int>(std::ceil(seg.length / step)));
    const double ds = seg.length / n;
    const double dc = (seg.c_end - seg.c_start) / seg.length;
    for (int i = 0; i < n; ++i) {
      // Heading is exact (quadratic in s); position by 8-point midpoint rule.
      const double s0 = i * ds;
      constexpr int kSub = 8;
      for (int k = 0; k < kSub; ++k) {
        const double sm = s0 + (k + 0.5) * ds / kSub;
        const double hm = h + seg.c_start * (sm - s0) + 0.5 * dc * (sm * sm - s0 * s0);
        p += (ds / kSub) * Eigen::Vector2d(std::cos(hm), std::sin(hm));
      }
      const double s1 = s0 + ds;
      h += seg.c_start * ds + 0.5 * dc * (s1 * s1 - s0 * s0);
      s += ds;
      path.s_.push_back(s);
      path.p_.push_back(p);
      path.heading_.push_back(h);
      path.curvature_.push_back(seg.c_start + dc * s1);
    }
  }
  return path;
}

Path2 Path2::from_points(const std::vector<Eigen::Vector2d>& points) {
  Path2 path;
  for (const auto& q : points) {
    if (!q.allFinite()) throw std::invalid_argument("Path2: non-finite point");
    if (!path.p_.empty() && (q - path.p_.back()).norm() < 1e-9) continue;
    path.s_.push_back(path.p_.empty() ? 0.0 : path.s_.back() + (q - path.p_.back()).norm());
    path.p_.push_back(q);
  }
  const std::size_t n = path.p_.size();
  if (n < 2) throw std::invalid_argument("Path2: needs at least 2 distinct points");
  path.heading_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == n ? n - 1 : i + 1;
    const Eigen::Vector2d d = path.p_[b] - path.p_[a];
    path.heading_[i] = std::atan2(d.y(), d.x());
    if (i > 0) {  // unwrap
      path.heading_[i] = path.heading_[i - 1] +
                         control::wrap_angle(path.heading_[i] - path.heading_[i - 1]);
    }
  }
  path.curvature_.assign(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    path.curvature_[i] =
        (path.heading_[i + 1] - path.heading_[i - 1]) / (path.s_[i + 1] - path.s_[i - 1]);
  }
  if (n > 2) {
    path.curvature_[0] = path.curvature_[1];
    path.curvature_[n - 1] = path.curvature_[n - 2];
  }
  return path;
}

Path2 Path2::from_samples(const std::vector<Eigen::Vector2d>& points,
                          const std::vector<double>& headings,
                          const std::vector<double>& curvatures) {
  if (points.size() != headings.size() || points.size() != curvatures.size()) {
    throw std::invalid_argument("Path2: points, headings and curvatures differ in size");
  }
  Path2 path;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& q = points[i];
    if (!q.allFinite() || !std::isfinite(headings[i]) || !std::isfinite(curvatures[i])) {
      throw std::invalid_argument("Path2: non-finite sample");
    }
    if (!path.p_.empty() && (q - path.p_.back()).norm() < 1e-9) continue;
    path.s_.push_back(path.p_.empty() ? 0.0 : path.s_.back() + (q - path.p_.back()).norm());
    path.p_.push_back(q);
    const double h = path.heading_.empty()
                         ? headings[i]
                         : path.heading_.back() + control::wrap_angle(headings[i] - path.heading_.back());
    path.heading_.push_back(h);
    path.curvature_.push_back(curvatures[i]);
  }
  if (path.p_.size() < 2) throw std::invalid_argument("Path2: needs at least 2 distinct points");
  return path;
}

std::size_t Path2::index_at(double s) const {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t i = it == s_.begin() ? 0 : static_cast<std::size_t>(it - s_.begin()) - 1;
  return std::min(i, s_.size() - 2);
}

double Path2::lerp(const std::vector<double>& v, double s) const {
  const std::size_t i = index_at(s);
  const double t = std::clamp((s - s_[i]) / (s_[i + 1] - s_[i]), 0.0, 1.0);
  return v[i] + t * (v[i + 1] - v[i]);
}

Eigen::Vector2d Path2::point(double s) const {
  const std::size_t i = index_at(s);
  const double t = std::clamp((s - s_[i]) / (s_[i + 1] - s_[i]), 0.0, 1.0);
  return p_[i] + t * (p_[i + 1] - p_[i]);
}

double Path2::heading(double s) const { return lerp(heading_, s); }
double Path2::curvature(double s) const { return lerp(curvature_, s); }

Pose2 Path2::pose_at(double s, double lateral, double theta) const {
  const Eigen::Vector2d p = point(s);
  const double h = heading(s);
  const Eigen::Vector2d n(-std::sin(h), std::cos(h));
  const Eigen::Vector2d q = p + lateral * n;
  return {q.x(), q.y(), control::wrap_angle(h + theta)};
}

Projection Path2::project(const Pose2& pose, std::optional<double> s_hint, double window) const {
  const Eigen::Vector2d q(pose.x, pose.y);
  std::size_t lo = 0;
  std::size_t hi = s_.size() - 1;
  if (s_hint && std::isfinite(*s_hint)) {
    lo = index_at(std::max(0.0, *s_hint - window));
    hi = std::min(s_.size() - 1, index_at(*s_hint + window) + 1);
  }
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = lo;
  double best_t = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    const Eigen::Vector2d d = p_[i + 1] - p_[i];
    const double t = std::clamp((q - p_[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double dist2 = (q - (p_[i] + t * d)).squaredNorm();
    if (dist2 < best) {
      best = dist2;
      best_i = i;
      best_t = t;
    }
  }
  Projection out;
  const std::size_t i = best_i;
  out.inside = !((i == 0 && best_t <= 0.0) || (i + 2 == s_.size() && best_t >= 1.0));
  double s = s_[i] + best_t * (s_[i + 1] - s_[i]);
  // The chord's normal differs from the curve's by up to step * c / 2, which
  // at 1.5 m from Γ is a millimetre in s: refine (q - P(s)) . T(s) = 0 with
  // Newton steps on the interpolated heading and curvature.
  if (out.inside) {
    for (int it = 0; it < 3; ++it) {
      const double h = heading(s);
      const Eigen::Vector2d t(std::cos(h), std::sin(h));
      const Eigen::Vector2d r = q - point(s);
      const double lateral = t.x() * r.y() - t.y() * r.x();
      const double denom = 1.0 - curvature(s) * lateral;
      if (!(denom > 1e-3)) break;  // beyond the centre of curvature: keep the chord foot
      s = std::clamp(s + r.dot(t) / denom, s_.front(), s_.back());
    }
  }
  const double h = heading(s);
  const Eigen::Vector2d tangent(std::cos(h), std::sin(h));
  out.foot = point(s);
  const Eigen::Vector2d r = q - out.foot;
  out.state.s = s;
  out.state.y = tangent.x() * r.y() - tangent.y() * r.x();  // left of the tangent > 0
  out.state.theta = control::wrap_angle(pose.yaw - h);
  out.state.curvature = curvature(s);
  return out;
}

}  // namespace edgetrack::data
