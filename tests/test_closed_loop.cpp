// Closed loop: controller + kinematic robot (lags, rate limits, saturation) on
// analytic paths, Frenet state from projecting the simulated pose.
#include <cmath>

#include <gtest/gtest.h>

#include "edgetrack/control/analysis.hpp"
#include "edgetrack/control/laws.hpp"
#include "edgetrack/data/closed_loop.hpp"

namespace ec = edgetrack::control;
namespace ed = edgetrack::data;
using ec::deg2rad;
using ec::RobotKind;

namespace {

struct LoopRun {
  std::vector<ed::LoopSample> log;
  ed::RobotModel model;
};

LoopRun run(RobotKind kind, ed::PathKind path_kind, double radius = 20.0, double y_offset = 0.5,
        double theta0 = 0.0, double s0 = 2.0, double y_d = 0.0) {
  LoopRun r{{}, ed::robot_preset(kind)};
  if (y_d != 0.0) r.model.controller.y_d = y_d;
  const double yd = r.model.controller.y_d;
  const auto side = ec::structure_side(yd);
  ed::PathOptions po;
  po.radius = radius;
  po.length = 80.0;
  po.turn = side == ec::Side::Right ? -1 : 1;
  const ed::Path2 path = ed::reference_path(path_kind, side, po);
  ed::ClosedLoopOptions o;
  o.y0 = yd + std::copysign(y_offset, yd);  // y_offset further from the structure
  o.theta0 = theta0;
  o.s0 = s0;
  r.log = ed::run_closed_loop(path, r.model, ed::sim_config(r.model), o);
  return r;
}

double settling_reference(const LoopRun& r) { return ec::settling_from_gain(r.model.controller.gains.k_y); }

}  // namespace

class SteeredRobots : public ::testing::TestWithParam<RobotKind> {};

TEST_P(SteeredRobots, SettleAsTheGainsPromiseOnAStraightRow) {
  const LoopRun r = run(GetParam(), ed::PathKind::Straight);
  ASSERT_GT(r.log.size(), 100u);
  const double d3 = settling_reference(r);
  const auto c = ed::convergence(r.log, r.model.controller.y_d, 2.0 * d3);
  const double predicted =
      ec::predicted_settling_distance(r.model.controller, c.initial_error, 0.0);
  ASSERT_TRUE(c.settled);
  EXPECT_NEAR(c.settling_distance, d3, 0.15 * d3);
  EXPECT_NEAR(c.settling_distance, predicted, 0.15 * predicted);
  EXPECT_LT(c.overshoot, 0.05);
  EXPECT_LT(c.steady_max, 0.01);
}

TEST_P(SteeredRobots, StayWithinOneCentimetreOnRadius20) {
  const LoopRun r = run(GetParam(), ed::PathKind::Circle, 20.0);
  const auto c = ed::convergence(r.log, r.model.controller.y_d, 2.0 * settling_reference(r));
  EXPECT_LT(c.steady_max, 0.01);
  EXPECT_LT(c.overshoot, 0.05);
}

TEST_P(SteeredRobots, FollowAnSCurve) {
  const LoopRun r = run(GetParam(), ed::PathKind::SCurve, 20.0);
  const auto c = ed::convergence(r.log, r.model.controller.y_d, 2.0 * settling_reference(r));
  EXPECT_LT(c.steady_max, 0.03);
  EXPECT_GT(r.log.back().truth.s, 60.0);  // reached the end
}

INSTANTIATE_TEST_SUITE_P(CarAnd4ws, SteeredRobots,
                         ::testing::Values(RobotKind::CarLike, RobotKind::FourWheelSteering),
                         [](const auto& param_info) { return std::string(ec::to_string(param_info.param)) == "4ws" ? "FourWS" : "Car"; });

// Largest |e_y(s) - solution of e'' = k_theta e' - k_theta k_y e| over 20 m,
// relative to |e0|, for the car-like robot with ideal actuators on a line.
static double car_deviation_from_closed_loop_equation(double e0) {
  ed::RobotModel m = ed::robot_preset(RobotKind::CarLike);
  m.lags = {0.0, 0.0, 0.0};
  m.controller.limits.steer_rate_max_front = 100.0;
  const ed::Path2 path = ed::reference_path(ed::PathKind::Straight, ec::Side::Left, {});
  ed::ClosedLoopOptions o;
  o.y0 = m.controller.y_d + e0;
  o.control_rate = 1000.0;
  ed::RobotSimConfig sim = ed::sim_config(m);
  sim.step = 1e-3;
  const auto log = ed::run_closed_loop(path, m, sim, o);
  const auto roots = ec::closed_loop_roots(m.controller);
  const double l1 = roots.first.real(), l2 = roots.second.real();
  const double a = e0 * l2 / (l2 - l1), b = -e0 * l1 / (l2 - l1);  // e(0) = e0, e'(0) = 0
  double worst = 0.0;
  for (const auto& s : log) {
    const double d = s.truth.s - log.front().truth.s;
    if (d > 20.0) break;
    const double expected = a * std::exp(l1 * d) + b * std::exp(l2 * d);
    worst = std::max(worst, std::abs((s.truth.y - m.controller.y_d) - expected));
  }
  return worst / std::abs(e0);
}

TEST(CarLike, MatchesTheClosedLoopEquationWithIdealActuators) {
  // Roots of lambda^2 - k_theta lambda + k_theta k_y: -0.5635 and -4.436 1/m.
  // Small signal: exact to 0.1 % (the alternative (lambda - k_theta)(lambda -
  // k_y) would be ~4 % off). 0.5 m: the tan/atan nonlinearity stays < 2 %.
  EXPECT_LT(car_deviation_from_closed_loop_equation(-0.05), 0.001);
  EXPECT_LT(car_deviation_from_closed_loop_equation(-0.5), 0.02);
}

TEST(FourWheelSteering, StaysParallelToTheRow) {
  const LoopRun r = run(RobotKind::FourWheelSteering, ed::PathKind::Straight);
  const double d3 = settling_reference(r);
  double worst_theta = 0.0, worst_theta_before = 0.0;
  for (const auto& s : r.log) {
    const double d = s.truth.s - r.log.front().truth.s;
    if (d > d3) worst_theta = std::max(worst_theta, std::abs(s.truth.theta));
    if (d < d3) worst_theta_before = std::max(worst_theta_before, std::abs(s.truth.theta));
  }
  EXPECT_LT(worst_theta, deg2rad(0.5));
  // Even while converging (theta_d ~ 14° < 15° switch) the body stays near 0,
  // the rear axle does the crabbing (paper's Fig. 14).
  EXPECT_LT(worst_theta_before, deg2rad(2.0));
}

TEST(FourWheelSteering, SwitchesToManoeuvrabilityBeyondTheThreshold) {
  // 2 m off: theta_d = atan(1) = 45° > 15° -> theta_r = theta_d, the body turns.
  const LoopRun r = run(RobotKind::FourWheelSteering, ed::PathKind::Straight, 20.0, 2.0);
  double max_theta = 0.0;
  bool switched = false;
  for (const auto& s : r.log) {
    max_theta = std::max(max_theta, std::abs(s.truth.theta));
    switched = switched || s.diagnostics.theta_r != 0.0;
  }
  EXPECT_TRUE(switched);
  EXPECT_GT(max_theta, deg2rad(10.0));
  const auto c = ed::convergence(r.log, r.model.controller.y_d, 20.0);
  EXPECT_LT(c.steady_max, 0.01);
}

class SkidStart : public ::testing::TestWithParam<double> {};
TEST_P(SkidStart, ConvergesFromLargeHeadingErrors) {
  const double theta0 = deg2rad(GetParam());
  const LoopRun r = run(RobotKind::SkidSteer, ed::PathKind::Straight, 20.0, 0.5, theta0, 10.0);
  ASSERT_GT(r.log.size(), 100u);
  const double threshold = r.model.controller.speed_profile.threshold;
  // Turns on the spot while the heading error exceeds the threshold.
  double moved = 0.0;
  bool spun = false;
  for (std::size_t i = 1; i < r.log.size(); ++i) {
    const auto& s = r.log[i];
    const double diff = std::abs(ec::wrap_angle(s.truth.theta - s.diagnostics.theta_d));
    if (diff > threshold + 1e-9) {
      EXPECT_EQ(s.command.v, 0.0);
      spun = true;
      moved += std::hypot(s.pose.x - r.log[i - 1].pose.x, s.pose.y - r.log[i - 1].pose.y);
    }
  }
  EXPECT_TRUE(spun);
  EXPECT_LT(moved, 0.05) << "only the speed lag's tail moves it while it spins";
  const auto c = ed::convergence(r.log, r.model.controller.y_d, 15.0);
  EXPECT_LT(c.steady_max, 0.01);
  EXPECT_LT(std::abs(r.log.back().truth.theta), deg2rad(0.5));
}
INSTANTIATE_TEST_SUITE_P(Headings, SkidStart, ::testing::Values(60.0, 120.0, -120.0, 175.0),
                         [](const auto& param_info) {
                           return "deg" + std::to_string(static_cast<int>(std::abs(param_info.param))) +
                                  (param_info.param < 0 ? "neg" : "");
                         });

TEST(SkidSteer, FollowsRadiusFive) {
  const LoopRun r = run(RobotKind::SkidSteer, ed::PathKind::Circle, 5.0);
  const auto c = ed::convergence(r.log, r.model.controller.y_d, 12.0);
  EXPECT_LT(c.steady_max, 0.01);
  EXPECT_GT(r.log.back().truth.s, 60.0);
}

TEST(Corner, CollisionBoundActsAndTheFrontStaysOffTheStructure) {
  // The row closes in ahead (R = 5 m) while the 4WS follows it at 0.9 m: the
  // front corner would touch it under plain tracking (paper's Fig. 3).
  const LoopRun r = run(RobotKind::FourWheelSteering, ed::PathKind::Corner, 5.0, 0.5, 0.0, 2.0, -0.9);
  int clamped = 0;
  double clearance = 1e9;
  for (const auto& s : r.log) {
    clamped += s.diagnostics.clamp != 0;
    clearance = std::min(clearance, s.clearance);
  }
  EXPECT_GT(clamped, 50);
  EXPECT_GT(clearance, 0.0);
  EXPECT_GT(r.log.back().truth.s, 40.0);
}

TEST(Corner, ConvexCornerIsTrackedAndNeverCrossed) {
  for (RobotKind kind : {RobotKind::SkidSteer, RobotKind::CarLike, RobotKind::FourWheelSteering}) {
    const LoopRun r = run(kind, ed::PathKind::CornerConvex, 2.0);
    double clearance = 1e9;
    for (const auto& s : r.log) clearance = std::min(clearance, s.clearance);
    EXPECT_GT(clearance, 0.2) << ec::to_string(kind);
    const auto c = ed::convergence(r.log, r.model.controller.y_d, 35.0);
    EXPECT_LT(c.steady_max, 0.01) << ec::to_string(kind);
  }
}

TEST(FourWheelSteering, ConstantRearSideslipGivesThePredictedOffset) {
  // With a rear slip beta, straight steady state: the true course is parallel
  // to Γ (theta_2 = -beta) and the yaw rate is 0 (tan dF = tan(dR + beta)).
  // Eq. (17) then needs k_theta (tan theta_2 - tan theta_d) = beta / L, so
  // tan theta_d = -beta (1 + 1 / (L k_theta)) and, by Eq. (6),
  // e_y = beta (1 + 1 / (L k_theta)) / |k_y| (small angles): a bias no
  // integral term removes, as expected of the paper's laws.
  ed::RobotModel m = ed::robot_preset(RobotKind::FourWheelSteering);
  const double beta = deg2rad(2.0);
  const auto path = ed::reference_path(ed::PathKind::Straight, ec::Side::Left, {});
  ed::RobotSimConfig sim = ed::sim_config(m);
  sim.slip_rear = beta;
  ed::ClosedLoopOptions o;
  o.y0 = m.controller.y_d;
  const auto log = ed::run_closed_loop(path, m, sim, o);
  ASSERT_GT(log.size(), 100u);
  const double e_final = log.back().truth.y - m.controller.y_d;
  const double L = m.controller.geometry.wheelbase, k_t = m.controller.gains.k_theta;
  const double predicted = std::tan(beta) * (1.0 + 1.0 / (L * k_t)) / std::abs(m.controller.gains.k_y);
  EXPECT_NEAR(e_final, predicted, 0.03 * predicted);
}

// Eq. (27) bounds θ̃_d from below (towards a structure on the right) only
// where θ̃_d points at it, i.e. e_y > 0, y > y_d; the bound there is
// -asin((y - T - a) / L1), and a < 0.301 L1 for every curvature (Eq. 26). So
// binding needs y_d < T + a + L1: 0.30 + 0.15 + 0.5 = 0.95 m for the skid
// preset (necessary, not sufficient: α >= alpha_min keeps θ̃_d gentle). At the
// paper's y_d = 1 m it never binds, whatever y >= 0.45 m and c(s) (for the
// skid-steer neither θ̃_d nor the bounds depend on θ̃); nearer
// than that it may bind the other way, turning the robot away from a
// structure it is about to touch. At y_d = 0.5 m the same sweep finds it binding.
TEST(CollisionBound, TheSkidPresetAtOneMetreNeverBindsFromAwayOfTheStructure) {
  auto bound_binds = [](double y_d) {
    ec::ControllerConfig c = ed::robot_preset(RobotKind::SkidSteer).controller;
    c.y_d = y_d;
    ec::Controller ctl(c);
    int binds = 0;
    for (double y = 0.45; y <= 3.0; y += 0.01) {
      for (double k = -10.0; k <= 10.0; k += 0.05) {
        binds += ctl.step({0.0, y, 0.1, k}, {}, 0.02).diagnostics.clamp != 0;
      }
    }
    return binds;
  };
  EXPECT_EQ(bound_binds(1.0), 0);
  EXPECT_GT(bound_binds(0.5), 10);
}
