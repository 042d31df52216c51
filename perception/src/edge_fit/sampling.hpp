#pragma once
// Arc-length sampling of a fitted spline with analytic heading and curvature,
// and constant-curvature extension of the ends. Private to perception/.
#include <Eigen/Core>
#include <vector>

#include "smoothing_spline.hpp"

namespace edgetrack::perception::detail {

struct Samples {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> headings;
  std::vector<double> curvatures;
};

// Samples r(u), u in [ua, ub], every `step` metres of arc length. Heading
// atan2(y', x') and curvature (x'y'' - y'x'') / |r'|^3 come from the spline's
// derivatives, not from the samples.
Samples sample_arc_length(const CubicSpline2& spline, double ua, double ub, double step);

// Extends both ends by `length` m on the circle (or line) of the end's
// heading and curvature, at `step` spacing. Returns the number of samples
// prepended.
std::size_t extend_ends(Samples* s, double length, double step);

}  // namespace edgetrack::perception::detail
