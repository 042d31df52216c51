#pragma once
// Estimate of the reference arc (BaseArc, smoothing_spline.hpp) the spline
// corrects. Private to perception/.
#include <Eigen/Core>
#include <vector>

#include "smoothing_spline.hpp"

namespace edgetrack::perception::detail {

// Circle (Kasa 1976) or line through `pts`, anchored at the foot of the
// middle point of `spline` on [ua, ub] and oriented by its heading there.
// active = false when no reference can be formed (then none is used).
BaseArc reference_arc(const CubicSpline2& spline, double ua, double ub,
                      const std::vector<Eigen::Vector2d>& pts);

}  // namespace edgetrack::perception::detail
