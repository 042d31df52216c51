#include "paper_plots.hpp"

#include "edgetrack/control/config.hpp"
#include "plot.hpp"

namespace edgetrack::apps {

using control::rad2deg;

void PaperTraces::add(double s_m, double ey_m, double theta_rad, double theta_d_rad, double left_rad,
                      double right_rad, double theta2_rad) {
  s.push_back(s_m);
  ey.push_back(100.0 * ey_m);
  theta.push_back(rad2deg(theta_rad));
  theta_d.push_back(rad2deg(theta_d_rad));
  bound_left.push_back(rad2deg(left_rad));
  bound_right.push_back(rad2deg(right_rad));
  theta2.push_back(rad2deg(theta2_rad));
}

void save_paper_plots(const std::string& dir, const PaperTraces& t, bool structure_right, bool four_ws) {
  if (t.s.empty()) return;
  const bool estimate = !t.ey_estimate.empty();
  LinePlot err{"Tracking error (paper Fig. 9 / 12)", t.s_label, "e_y [cm]", {}};
  err.series.push_back(make_series(estimate ? "true e_y = y - y_d" : "e_y = y - y_d", t.s, t.ey, "blue"));
  if (estimate) err.series.push_back(make_series("estimated e_y", t.s, t.ey_estimate, "orange", true));
  save_plot(err, dir + "/error_y.png");

  LinePlot head{"Headings and collision bound (paper Fig. 10 / 13)", t.s_label, "angle [deg]", {}};
  head.series.push_back(make_series("theta", t.s, t.theta, "blue"));
  head.series.push_back(make_series("theta_d (clamped)", t.s, t.theta_d, "magenta"));
  if (four_ws) head.series.push_back(make_series("theta_2 = theta + delta_R", t.s, t.theta2, "black"));
  head.series.push_back(structure_right ? make_series("theta_col_right", t.s, t.bound_right, "red")
                                        : make_series("theta_col_left", t.s, t.bound_left, "red"));
  save_plot(head, dir + "/heading.png");

  if (four_ws) {
    LinePlot par{"theta_2 and theta (paper Fig. 14)", t.s_label, "angle [deg]", {}};
    par.series.push_back(make_series("theta_2 = theta + delta_R", t.s, t.theta2, "black"));
    par.series.push_back(make_series("theta", t.s, t.theta, "blue"));
    save_plot(par, dir + "/theta2.png");
  }
}

}  // namespace edgetrack::apps
