// The controller's documented behaviour at its singularities and limits.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "edgetrack/control/controller.hpp"
#include "edgetrack/control/laws.hpp"

namespace ec = edgetrack::control;
using ec::deg2rad;

namespace {

ec::ControllerConfig config(ec::RobotKind kind) {
  ec::ControllerConfig c;
  c.kind = kind;
  if (kind == ec::RobotKind::SkidSteer) {
    c.y_d = 1.0;
    c.geometry = {0.6, 0.25, 0.5, 0.05};
    c.limits.v_max = 1.0;
  }
  return c;
}

bool finite(const ec::Command& c) {
  return std::isfinite(c.v) && std::isfinite(c.omega) && std::isfinite(c.delta_f) &&
         std::isfinite(c.delta_r);
}

}  // namespace

TEST(Controller, RejectsInvalidConfigurationNamingTheField) {
  auto c = config(ec::RobotKind::CarLike);
  c.gains.k_y = 0.5;
  c.geometry.wheelbase = -1.0;
  try {
    ec::Controller ctl(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gains.k_y"), std::string::npos) << what;
    EXPECT_NE(what.find("geometry.wheelbase"), std::string::npos) << what;
  }
  c = config(ec::RobotKind::CarLike);
  c.y_d = 0.0;
  EXPECT_THROW(ec::Controller{c}, std::invalid_argument);
}

TEST(Controller, OnTheLineWithNoErrorCommandsStraight) {
  for (auto kind : {ec::RobotKind::SkidSteer, ec::RobotKind::CarLike, ec::RobotKind::FourWheelSteering}) {
    ec::Controller ctl(config(kind));
    const double y_d = ctl.config().y_d;
    const auto r = ctl.step({0.0, y_d, 0.0, 0.0}, {}, 0.02);
    EXPECT_NEAR(r.command.omega, 0.0, 1e-12);
    EXPECT_NEAR(r.command.delta_f, 0.0, 1e-12);
    EXPECT_NEAR(r.command.delta_r, 0.0, 1e-12);
    EXPECT_NEAR(r.command.v, ctl.config().v_desired, 1e-12);
  }
}

TEST(Controller, NonFiniteInputStopsTheRobot) {
  ec::Controller ctl(config(ec::RobotKind::FourWheelSteering));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (ec::FrenetState s : {ec::FrenetState{0, nan, 0, 0}, ec::FrenetState{0, -1.5, inf, 0},
                            ec::FrenetState{nan, -1.5, 0, 0}, ec::FrenetState{0, -1.5, 0, -inf}}) {
    const auto r = ctl.step(s, {}, 0.02);
    EXPECT_FALSE(r.diagnostics.input_valid);
    EXPECT_EQ(r.command.v, 0.0);
    EXPECT_TRUE(finite(r.command));
  }
  const auto r = ctl.step({0, -1.5, 0, 0}, {nan, 0, 0, 0}, 0.02);
  EXPECT_FALSE(r.diagnostics.input_valid);
  EXPECT_EQ(r.command.v, 0.0);
}

TEST(Controller, TimeGoingBackwardsHoldsTheSteering) {
  ec::Controller ctl(config(ec::RobotKind::CarLike));
  const auto first = ctl.step({0, -2.5, 0, 0}, {}, 0.1);  // large error: steers
  ASSERT_GT(std::abs(first.command.delta_f), 0.0);
  for (double dt : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    const auto r = ctl.step({0, -0.5, 0.3, 0}, first.command, dt);
    EXPECT_FALSE(r.diagnostics.dt_valid);
    EXPECT_DOUBLE_EQ(r.command.delta_f, first.command.delta_f);
    EXPECT_TRUE(finite(r.command));
  }
}

TEST(Controller, AlphaAtOrBelowZeroIsFlooredAndFinite) {
  // y c >= 1: the reference point is at or beyond the centre of curvature.
  for (auto kind : {ec::RobotKind::SkidSteer, ec::RobotKind::CarLike, ec::RobotKind::FourWheelSteering}) {
    ec::Controller ctl(config(kind));
    const double y = ctl.config().y_d;
    const auto r = ctl.step({0, y, 0.1, 2.0 / y}, {}, 0.02);  // alpha = -1
    EXPECT_TRUE(r.diagnostics.alpha_floored);
    EXPECT_DOUBLE_EQ(r.diagnostics.alpha, ctl.config().guards.alpha_min);
    EXPECT_TRUE(finite(r.command));
  }
}

TEST(Controller, ZeroSpeedStillSteersTheSkidOnTheSpot) {
  auto c = config(ec::RobotKind::SkidSteer);
  c.v_desired = 0.0;
  ec::Controller ctl(c);
  const auto r = ctl.step({0, 1.0, deg2rad(40), 0.3}, {}, 0.02);
  EXPECT_EQ(r.command.v, 0.0);
  EXPECT_LT(r.command.omega, 0.0);  // turns back towards theta_d ~ 0
  // car-like at v = 0: Eq. (17) does not divide by v; steering is still commanded
  auto car = config(ec::RobotKind::CarLike);
  car.v_desired = 0.0;
  ec::Controller ctl_car(car);
  const auto rc = ctl_car.step({0, -2.0, 0.0, 0.0}, {}, 1.0);
  EXPECT_EQ(rc.command.v, 0.0);
  EXPECT_GT(rc.command.delta_f, 0.0);  // 0.5 m too far right of a left row: steer left
  EXPECT_EQ(rc.command.omega, 0.0);
}

TEST(Controller, HeadingAtNinetyDegreesUsesTheFallback) {
  for (auto kind : {ec::RobotKind::SkidSteer, ec::RobotKind::CarLike, ec::RobotKind::FourWheelSteering}) {
    ec::Controller ctl(config(kind));
    const double y = ctl.config().y_d;
    for (double th : {89.999, 90.0, 95.0, 120.0, 179.0, 180.0}) {
      ctl.reset();
      const auto r = ctl.step({0, y, deg2rad(th), 0.0}, {}, 1.0);
      EXPECT_DOUBLE_EQ(r.diagnostics.fallback_weight, 1.0);
      EXPECT_TRUE(finite(r.command));
      if (kind == ec::RobotKind::SkidSteer) {
        EXPECT_EQ(r.command.v, 0.0) << "turns on the spot";
        EXPECT_LT(r.command.omega, 0.0) << th;  // back towards 0 the short way
      }
    }
  }
}

TEST(Controller, OverlapTurnsHardAwayFromTheStructure) {
  // Structure on the right, reference point past it: (y - T - a) / L1 <= -1.
  auto c = config(ec::RobotKind::CarLike);
  c.y_d = 1.5;
  ec::Controller right(c);
  const auto r = right.step({0, -1.2, 0.0, 0.0}, {}, 1.0);
  EXPECT_TRUE(r.diagnostics.overlap);
  EXPECT_EQ(r.diagnostics.clamp, -1);
  EXPECT_DOUBLE_EQ(r.diagnostics.theta_d, c.guards.theta_d_max);  // head left, away
  EXPECT_GT(r.command.delta_f, 0.0);
  EXPECT_TRUE(finite(r.command));
}

TEST(Controller, SteeringRespectsAngleAndRateLimits) {
  ec::Controller ctl(config(ec::RobotKind::FourWheelSteering));
  const auto& lim = ctl.config().limits;
  ec::Command last{};
  for (int i = 0; i < 50; ++i) {
    const auto r = ctl.step({0, -6.0, deg2rad(-30), 0.4}, last, 0.02);
    EXPECT_LE(std::abs(r.command.delta_f), lim.steer_max_front + 1e-12);
    EXPECT_LE(std::abs(r.command.delta_r), lim.steer_max_rear + 1e-12);
    EXPECT_LE(std::abs(r.command.delta_f - last.delta_f), lim.steer_rate_max_front * 0.02 + 1e-12);
    EXPECT_LE(std::abs(r.command.delta_r - last.delta_r), lim.steer_rate_max_rear * 0.02 + 1e-12);
    EXPECT_LE(std::abs(r.command.omega), lim.omega_max + 1e-12);
    last = r.command;
  }
}

TEST(Controller, StopHoldsSteeringAndZeroesSpeed) {
  ec::Controller ctl(config(ec::RobotKind::CarLike));
  const auto moving = ctl.step({0, -2.5, 0.0, 0.0}, {}, 1.0);
  const auto stop = ctl.stop(moving.command, 0.02);
  EXPECT_EQ(stop.command.v, 0.0);
  EXPECT_EQ(stop.command.omega, 0.0);
  EXPECT_DOUBLE_EQ(stop.command.delta_f, moving.command.delta_f);
}
