// Property test: random finite inputs, including y c >= 1, v = 0 and huge
// gains, always give finite commands within the limits.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "edgetrack/control/controller.hpp"

namespace ec = edgetrack::control;

TEST(ControllerProperty, EveryOutputIsFiniteAndWithinLimits) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto pick = [&](double lo, double hi) { return lo + (hi - lo) * 0.5 * (u(rng) + 1.0); };
  auto log_pick = [&](double lo, double hi) { return std::exp(pick(std::log(lo), std::log(hi))); };
  const ec::RobotKind kinds[] = {ec::RobotKind::SkidSteer, ec::RobotKind::CarLike,
                                 ec::RobotKind::FourWheelSteering};
  int alpha_nonpositive = 0, zero_speed = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    ec::ControllerConfig c;
    c.kind = kinds[trial % 3];
    c.y_d = (u(rng) > 0 ? 1.0 : -1.0) * log_pick(0.05, 10.0);
    c.v_desired = trial % 7 == 0 ? 0.0 : pick(0.0, 3.0);
    c.gains = {-log_pick(1e-3, 1e4), -log_pick(1e-3, 1e4), -log_pick(1e-3, 1e4)};
    c.geometry = {log_pick(0.2, 5.0), log_pick(0.01, 2.0), log_pick(0.05, 5.0), pick(0.0, 0.5)};
    c.rear_switch.smooth = trial % 2 == 0;
    ec::Controller ctl(c);
    const auto& lim = c.limits;
    ec::Command measured{};
    ec::Command last{};
    bool has_last = false;
    for (int k = 0; k < 100; ++k) {
      const double y = pick(-20.0, 20.0);
      double curvature = trial % 5 == 0 ? pick(-50.0, 50.0) : pick(-1.0, 1.0);
      if (k % 10 == 0) curvature = 1.5 / y;  // y c = 1.5: alpha < 0
      alpha_nonpositive += (1.0 - y * curvature) <= 0.0;
      const ec::FrenetState s{pick(-100, 100), y, pick(-ec::kPi, ec::kPi), curvature};
      measured.v = k % 4 == 0 ? 0.0 : pick(0.0, 3.0);
      zero_speed += measured.v == 0.0;
      measured.delta_f = pick(-1.5, 1.5);  // even beyond the limits
      measured.delta_r = pick(-1.5, 1.5);
      const double dt = k % 13 == 0 ? 0.0 : log_pick(1e-4, 1.0);
      const auto r = ctl.step(s, measured, dt);
      const auto& cmd = r.command;
      ASSERT_TRUE(std::isfinite(cmd.v) && std::isfinite(cmd.omega) && std::isfinite(cmd.delta_f) &&
                  std::isfinite(cmd.delta_r))
          << "trial " << trial << " step " << k;
      ASSERT_GE(cmd.v, 0.0);
      ASSERT_LE(cmd.v, lim.v_max + 1e-12);
      ASSERT_LE(std::abs(cmd.omega), lim.omega_max + 1e-9);
      if (c.kind != ec::RobotKind::SkidSteer) {
        ASSERT_LE(std::abs(cmd.delta_f), lim.steer_max_front + 1e-12);
        ASSERT_LE(std::abs(cmd.delta_r), lim.steer_max_rear + 1e-12);
        if (has_last) {
          const double step = std::max(dt, 0.0);
          ASSERT_LE(std::abs(cmd.delta_f - last.delta_f), lim.steer_rate_max_front * step + 1e-12);
          ASSERT_LE(std::abs(cmd.delta_r - last.delta_r), lim.steer_rate_max_rear * step + 1e-12);
        }
      }
      if (c.kind == ec::RobotKind::CarLike) {
        ASSERT_EQ(cmd.delta_r, 0.0);
      }
      const auto& d = r.diagnostics;
      ASSERT_TRUE(std::isfinite(d.theta_d) && std::isfinite(d.e_theta) && std::isfinite(d.e_r) &&
                  std::isfinite(d.theta_col_left) && std::isfinite(d.theta_col_right));
      ASSERT_LE(std::abs(d.theta_d), c.guards.theta_d_max + 1e-12);
      last = cmd;
      has_last = true;
    }
  }
  // 10^5 steps in all, and the singular cases were really exercised.
  EXPECT_GT(alpha_nonpositive, 5000);
  EXPECT_GT(zero_speed, 20000);
}
