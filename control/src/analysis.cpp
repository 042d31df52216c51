#include "edgetrack/control/analysis.hpp"

#include <algorithm>
#include <cmath>

namespace edgetrack::control {
namespace {

// Distance-domain heading gain of the law.
double heading_gain(const ControllerConfig& c) {
  if (c.kind == RobotKind::SkidSteer) {
    const double v = std::max(std::min(c.v_desired, c.limits.v_max), 1e-3);
    return c.gains.k_theta / v;
  }
  return c.gains.k_theta;
}

}  // namespace

ClosedLoopRoots closed_loop_roots(const ControllerConfig& c) {
  if (c.kind == RobotKind::FourWheelSteering) return {c.gains.k_y, c.gains.k_r};
  // lambda^2 - k lambda + k k_y = 0
  const double k = heading_gain(c);
  const std::complex<double> disc = std::sqrt(std::complex<double>(k * k - 4.0 * k * c.gains.k_y));
  const std::complex<double> a = 0.5 * (k + disc), b = 0.5 * (k - disc);
  return a.real() >= b.real() ? ClosedLoopRoots{a, b} : ClosedLoopRoots{b, a};
}

double predicted_settling_distance(const ControllerConfig& c, double e0, double theta0) {
  // Integrate the linear system (RK4, 1 mm) and find the last exit of the band.
  const double k_y = c.gains.k_y;
  const double k = heading_gain(c);
  const bool four_ws = c.kind == RobotKind::FourWheelSteering;
  const double band = 0.05 * std::abs(e0);
  const double ds = 1e-3;
  const double horizon = 40.0 * 3.0 / std::abs(k_y);
  // state: (e, z) with z = e' (car, skid) or z = e_r (4WS)
  auto f = [&](double e, double z, double& de, double& dz) {
    if (four_ws) {
      de = k_y * e + (c.gains.k_r / c.gains.k_theta) * z;
      dz = c.gains.k_r * z;
    } else {
      de = z;
      dz = k * z - k * k_y * e;
    }
  };
  double e = e0, z = std::tan(theta0);
  double last_outside = 0.0;
  for (double s = 0.0; s < horizon; s += ds) {
    if (std::abs(e) > band) last_outside = s + ds;
    double a1, b1, a2, b2, a3, b3, a4, b4;
    f(e, z, a1, b1);
    f(e + 0.5 * ds * a1, z + 0.5 * ds * b1, a2, b2);
    f(e + 0.5 * ds * a2, z + 0.5 * ds * b2, a3, b3);
    f(e + ds * a3, z + ds * b3, a4, b4);
    e += ds / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    z += ds / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4);
  }
  return last_outside;
}

}  // namespace edgetrack::control
