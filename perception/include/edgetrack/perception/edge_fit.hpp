#pragma once
// Edge points (2D, odom frame) -> one curvature-continuous edge curve Γ(s),
// plus the baselines the benchmark compares with. All three return the same
// type so scan2edge runs them through one code path.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edgetrack/data/path.hpp"

namespace edgetrack::perception {

struct EdgeFitConfig {
  double noise_sigma = 0.03;   // m, expected scatter of edge points about Γ; sets the stiffness
  double smoothing = -1.0;     // spline penalty; < 0: derived from noise_sigma (see .cpp)
  double knot_spacing = 0.5;   // m between spline knots along the edge
  double sample_step = 0.05;   // m between the samples of the returned Path2
  double max_gap = 4.0;        // m; a larger gap between ordered points splits the edge
  double extrapolate = 3.0;    // m the curve may extend past its first/last point
  int min_points = 4;
};

struct EdgeFit {
  bool valid = false;
  std::string reason;           // why not valid ("too few points", ...)
  data::Path2 curve;            // Γ oriented along the travel direction given
  double rms_residual = 0.0;    // m, of the points about the curve
  std::size_t points_used = 0;
};

// The method: order and denoise the points, fit a penalised smoothing spline
// (C2), sample it with analytic heading and curvature.
EdgeFit fit_edge_curve(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& travel_direction,
                       const EdgeFitConfig& config = {});

// Baseline of the paper: one second-order polynomial y = a + b x + c x^2 in
// the frame of `robot` (x forward), least squares.
EdgeFit fit_poly2(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot,
                  const EdgeFitConfig& config = {});

// Baseline: a single RANSAC line per scan (inlier threshold in metres).
EdgeFit fit_line(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot,
                 double inlier_threshold = 0.1, const EdgeFitConfig& config = {});

}  // namespace edgetrack::perception
