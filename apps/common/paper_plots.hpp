#pragma once
// The paper's figures as PNG, shared by control-sim and follow: tracking
// error vs s (Fig. 9 / 12), theta, theta_d and the collision bound vs s
// (Fig. 10 / 13), theta_2 and theta (Fig. 14, 4WS).
#include <string>
#include <vector>

namespace edgetrack::apps {

// One sample per step, in plot units (cm, deg). ey_estimate may stay empty
// (no estimate, e.g. control-sim) or hold NaN where the estimate is invalid.
struct PaperTraces {
  std::string s_label = "s [m]";
  std::vector<double> s, ey, ey_estimate, theta, theta_d, bound_left, bound_right, theta2;
  void add(double s_m, double ey_m, double theta_rad, double theta_d_rad, double left_rad, double right_rad,
           double theta2_rad);
};

// Writes dir/error_y.png, dir/heading.png and, for 4WS, dir/theta2.png. The
// bound drawn is the one on the structure's side. Nothing is written for an
// empty trace.
void save_paper_plots(const std::string& dir, const PaperTraces& t, bool structure_right, bool four_ws);

}  // namespace edgetrack::apps
