#pragma once
// The closed loop the laws impose, linearised on a straight edge (alpha = 1),
// with ideal actuators. Derivation in docs/control.md.
//   car-like: e'' = k e' - k k_y e, k = k_theta            (paper's Eq. (19))
//   skid:     the same with k = k_theta / v (Eq. (10) is in time)
//   4WS:      e' = k_y e + (k_r / k_theta) e_r, e_r' = k_r e_r (rear law, Eq. (22)-(23))
#include <complex>

#include "edgetrack/control/config.hpp"

namespace edgetrack::control {

struct ClosedLoopRoots {
  std::complex<double> first;   // 1/m, the slower one (largest real part)
  std::complex<double> second;
};

ClosedLoopRoots closed_loop_roots(const ControllerConfig& config);

// Distance along s after which |e_y| stays within 5 % of |e0| for the
// linearised loop, from e_y(0) = e0 and heading error theta0 (rad, body) at
// the start (rear angle 0).
double predicted_settling_distance(const ControllerConfig& config, double e0, double theta0 = 0.0);

}  // namespace edgetrack::control
