#pragma once
// Edge points (2D, odom frame) -> one curvature-continuous edge curve Γ(s),
// plus the baselines the benchmark compares with. All three return the same
// type so scan2edge runs them through one code path.
// Method, stiffness rule and measured accuracy/speed: docs/edge_fit.md.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "edgetrack/data/path.hpp"

namespace edgetrack::perception {

// Every knob with what it buys and what it costs. Defaults suit trunk
// centres 2-4 m apart and wall/hedge points a few cm apart, σ 1-6 cm.
struct EdgeFitConfig {
  // m, expected scatter of edge points about Γ (normal to it). Sets the
  // stiffness by Reinsch's rule: the residual sum of squares of the fit is
  // N * noise_sigma^2 (with robust_fit, Tukey-weighted: noise_sigma^2 * sum
  // w). Too small: the curve follows the noise (wiggly heading and
  // curvature); too large: arcs and corners are flattened (y and c bias).
  double noise_sigma = 0.03;
  // Spline penalty lambda (m^5: the weight of the integral of |r'''|^2 du
  // against the sum of squared residuals); < 0: chosen by the rule above
  // within the bandwidth bounds below. >= 0: used as is (one banded solve
  // per round instead of 3-6, no adaptation to the data).
  double smoothing = -1.0;
  // m; bounds on the equivalent-kernel half-width h of the smoother (lambda =
  // density * h^6, Silverman 1984). min: the curve never bends on a scale
  // shorter than this (a 90-degree corner is rounded over about this length);
  // max: the stiff limit, where the fit tends to a parametric quadratic.
  double min_bandwidth = 1.0;
  double max_bandwidth = 40.0;
  // m between spline knots along the edge. Smaller: finer curvature
  // resolution; cost linear in the number of knots (banded solve).
  double knot_spacing = 0.5;
  // m between the samples of the returned Path2 (position, heading and
  // curvature are interpolated linearly between them by Path2). The chord
  // error is step^2 * c / 8: 0.06 mm at 0.1 m on R = 20 m. Smaller: cost of
  // the fit's sampling and of every projection grows as 1/step, no accuracy.
  double sample_step = 0.1;
  // m; an MST edge longer than this splits the points, and the first piece
  // along travel is fitted. Must exceed the widest gap to bridge (3 missing
  // trees at 4 m = 16 m); too large lets the next row across a headland join.
  double max_gap = 18.0;
  // m the curve extends past its first/last data point, at the end's constant
  // curvature (C2 at the junction). Longer: the robot projects inside from
  // further back, but the extension is a guess whose error grows as
  // c_err * d^2 / 2.
  double extrapolate = 3.0;
  // Outlier gate: a point farther than max(outlier_k * max(noise_sigma,
  // robust scale of the residuals), outlier_min) from the curve is dropped.
  // Lower: fewer outliers kept, but true points at sharp corners may go too.
  double outlier_k = 4.0;
  double outlier_min = 0.3;  // m
  // The robust fit for rows (docs/edge_fit.md): the initial robust fits
  // graduated from 8 m to 2 m (a stiff curve's misfit of an S-curve's far
  // trunks no longer passes for noise and opens the gate to weeds near the
  // robot), and Tukey-biweight weights for the points inside the gate with a
  // weighted Reinsch target, from 10 inliers on (the robust scale of fewer is
  // too rough): a few weeds among the trunks cannot make the curve flexible
  // enough to reach them. At a wall's 90-degree corner the true points the C2
  // curve cannot follow lose their pull too (the corner is cut by 1.25 m
  // instead of 0.48 m). false: the method up to session 7 (stiff initial
  // fits, unit weights). On for rows, off in the indoor profile.
  bool robust_fit = true;
  int min_points = 4;        // fewer finite, connected inliers: valid = false
};

struct EdgeFit {
  bool valid = false;
  std::string reason;           // why not valid ("too few points", ...)
  data::Path2 curve;            // Γ oriented along the travel direction given
  double rms_residual = 0.0;    // m, of the inliers about the curve (normal distance)
  std::size_t points_used = 0;  // inliers that shaped the curve
  double lambda = 0.0;          // penalty used (edgetrack only)
  double first_s = 0.0;         // arc length on `curve` of the first / last data
  double last_s = 0.0;          // point; outside [first_s, last_s] it is extrapolated
};

// The method: order the points (longest path of a minimum spanning tree),
// reject outliers, fit a penalised cubic smoothing spline (C2, third-
// derivative penalty, stiffness from noise_sigma), sample it at arc length
// with analytic heading and curvature. Non-finite points are dropped (they
// count as missing). travel_direction: any non-zero vector.
// Throws std::invalid_argument for a bad config (the message names the field);
// returns valid = false with a reason for bad data, never a made-up curve.
EdgeFit fit_edge_curve(const std::vector<Eigen::Vector2d>& points,
                       const Eigen::Vector2d& travel_direction, const EdgeFitConfig& config = {});

// Baseline of the paper: one second-order polynomial y = a + b x + c x^2 in
// the frame of `robot` (x forward), least squares, over the x range of the
// points and back to the robot (x = 0), with extrapolate m of margin.
EdgeFit fit_poly2(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot,
                  const EdgeFitConfig& config = {});

// Baseline: a single RANSAC line per scan (inlier threshold in metres),
// deterministic (fixed seed), refined by least squares on its inliers,
// oriented along the robot's heading and extended back to the robot.
EdgeFit fit_line(const std::vector<Eigen::Vector2d>& points, const data::Pose2& robot,
                 double inlier_threshold = 0.1, const EdgeFitConfig& config = {});

}  // namespace edgetrack::perception
