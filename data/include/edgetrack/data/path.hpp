#pragma once
// A planar curve parametrised by arc length, with heading and curvature, and a
// robust Frenet projection. Used for analytic reference paths, true edges and
// ground truth.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "edgetrack/control/types.hpp"

namespace edgetrack::data {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// One piece of a path: curvature varies linearly from c_start to c_end over
// `length` (line: both 0; arc: equal; clothoid: different).
struct PathSegment {
  double length = 0.0;
  double c_start = 0.0;
  double c_end = 0.0;
};

struct Projection {
  control::FrenetState state{};
  bool inside = true;  // false: the closest point is an end of the path
  Eigen::Vector2d foot = Eigen::Vector2d::Zero();
};

class Path2 {
 public:
  // Integrates the segments from `start` at spacing `step` (m).
  static Path2 from_segments(const Pose2& start, const std::vector<PathSegment>& segments,
                             double step = 0.01);
  // A polyline; heading and curvature from central differences. Needs >= 2
  // distinct points; throws std::invalid_argument otherwise.
  static Path2 from_points(const std::vector<Eigen::Vector2d>& points);
  // Samples of a smooth curve with their own (analytic) heading and
  // curvature, e.g. a fitted spline sampled densely. Arc length from the
  // points. Needs >= 2 distinct points and equal sizes; throws
  // std::invalid_argument otherwise.
  static Path2 from_samples(const std::vector<Eigen::Vector2d>& points,
                            const std::vector<double>& headings,
                            const std::vector<double>& curvatures);

  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  std::size_t size() const { return s_.size(); }
  Eigen::Vector2d point(double s) const;
  double heading(double s) const;  // continuous (unwrapped), rad
  double curvature(double s) const;
  const std::vector<Eigen::Vector2d>& points() const { return p_; }

  // Pose at arc length s, offset laterally by `lateral` (left positive) and
  // rotated by `theta` from the tangent.
  Pose2 pose_at(double s, double lateral = 0.0, double theta = 0.0) const;

  // Closest point of the path to (x, y); with a hint, only arc lengths within
  // `window` of it are searched (keeps an S-curve from snapping to its other
  // lobe). The Frenet heading error is yaw minus the tangent, wrapped.
  Projection project(const Pose2& pose, std::optional<double> s_hint = std::nullopt,
                     double window = 5.0) const;

 private:
  std::size_t index_at(double s) const;
  double lerp(const std::vector<double>& v, double s) const;

  std::vector<double> s_;
  std::vector<Eigen::Vector2d> p_;
  std::vector<double> heading_;
  std::vector<double> curvature_;
};

}  // namespace edgetrack::data
