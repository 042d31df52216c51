#pragma once
// Orders unorganised edge points along the edge: grid nodes, Euclidean
// minimum spanning tree, its longest path (Lee 2000, "Curve reconstruction
// from unorganized points", CAGD 17). Private to perception/.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace edgetrack::perception::detail {

struct Ordering {
  bool ok = false;
  std::string reason;
  // Ordered nodes of the longest MST path, oriented along the travel
  // direction, with their chord-length parameter and point count.
  std::vector<Eigen::Vector2d> nodes;
  std::vector<double> node_u;
  std::vector<double> node_w;
  // Per input point: initial parameter on the path, or NaN when the point is
  // not in the chosen component (beyond a gap wider than max_gap).
  std::vector<double> point_u;
};

// cell: grid size of the nodes (m); max_gap: MST edges longer than this split
// the points; the first component along `travel` (unit) with at least
// min_points points is kept.
Ordering order_points(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& travel,
                      double cell, double max_gap, int min_points);

}  // namespace edgetrack::perception::detail
