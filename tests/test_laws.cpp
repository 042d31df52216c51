// The paper's laws as pure functions, checked on cases with known answers.
#include <cmath>

#include <gtest/gtest.h>

#include "edgetrack/control/laws.hpp"

namespace ec = edgetrack::control;
using ec::deg2rad;
using ec::kPi;

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(ec::wrap_angle(0.0), 0.0);
  EXPECT_NEAR(ec::wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(ec::wrap_angle(-kPi), kPi, 1e-12);  // (-pi, pi]
  EXPECT_NEAR(ec::wrap_angle(deg2rad(190)), deg2rad(-170), 1e-12);
  EXPECT_NEAR(ec::wrap_angle(-deg2rad(370)), -deg2rad(10), 1e-12);
}

struct HeadingCase {
  double e_y, alpha, k_y, expected;
};
class DesiredHeading : public ::testing::TestWithParam<HeadingCase> {};
TEST_P(DesiredHeading, IsEquationSix) {
  const auto c = GetParam();
  EXPECT_NEAR(ec::desired_heading(c.e_y, c.alpha, c.k_y), c.expected, 1e-12);
}
INSTANTIATE_TEST_SUITE_P(
    Table, DesiredHeading,
    ::testing::Values(HeadingCase{0.0, 1.0, -0.5, 0.0},
                      // too far left (e_y > 0): head right, atan(-0.25)
                      HeadingCase{0.5, 1.0, -0.5, std::atan(-0.25)},
                      HeadingCase{-0.5, 1.0, -0.5, std::atan(0.25)},
                      // alpha = 0.5 doubles the slope
                      HeadingCase{0.5, 0.5, -0.5, std::atan(-0.5)},
                      HeadingCase{1e6, 1.0, -0.5, -kPi / 2 + 2e-6}));

TEST(DesiredHeading, ClosesTheLateralLoopToFirstOrder) {
  // e_y' = alpha tan(theta_d) must equal k_y e_y (Eq. 5-7).
  for (double e : {-2.0, -0.3, 0.1, 1.7}) {
    for (double alpha : {0.3, 1.0, 2.5}) {
      const double t = ec::desired_heading(e, alpha, -0.5);
      EXPECT_NEAR(alpha * std::tan(t), -0.5 * e, 1e-12);
    }
  }
}

TEST(StructureOffset, MatchesEquation26AndIsSmoothAtZero) {
  const double l1 = 1.6;
  for (double c : {0.5, 0.1, -0.2, 2.0}) {
    const double gamma = std::atan(l1 * c);
    const double paper = (1.0 - std::cos(gamma)) / c;
    EXPECT_NEAR(ec::structure_offset(l1, c, ec::Side::Right), paper, 1e-12);
    EXPECT_NEAR(ec::structure_offset(l1, c, ec::Side::Left), -paper, 1e-12);
  }
  EXPECT_DOUBLE_EQ(ec::structure_offset(l1, 0.0, ec::Side::Right), 0.0);
  // a ~ L1^2 c / 2 for small c
  EXPECT_NEAR(ec::structure_offset(l1, 1e-6, ec::Side::Right), l1 * l1 * 1e-6 / 2, 1e-15);
}

struct BoundCase {
  double y, c;
  ec::Side side;
  double expected_right, expected_left;
  bool overlap;
};
class CollisionBound : public ::testing::TestWithParam<BoundCase> {};
TEST_P(CollisionBound, SolvesEquation25) {
  const auto c = GetParam();
  const ec::Geometry g{1.2, 0.6, 1.6, 0.0};
  const auto b = ec::collision_bounds(c.y, c.c, c.side, g);
  EXPECT_NEAR(b.right, c.expected_right, 1e-9);
  EXPECT_NEAR(b.left, c.expected_left, 1e-9);
  EXPECT_EQ(b.overlap, c.overlap);
}
INSTANTIATE_TEST_SUITE_P(
    Table, CollisionBound,
    ::testing::Values(
        // Paper's outdoor case: row on the left at 1.5 m, T = 0.6, L1 = 1.6, straight.
        BoundCase{-1.5, 0.0, ec::Side::Left, -kPi / 2, std::asin(0.9 / 1.6), false},
        BoundCase{1.5, 0.0, ec::Side::Right, -std::asin(0.9 / 1.6), kPi / 2, false},
        // Far away: ratio >= 1 -> the default ±90°, not a stop.
        BoundCase{5.0, 0.0, ec::Side::Right, -kPi / 2, kPi / 2, false},
        // Exactly at T from the row: the body must not turn towards it at all.
        BoundCase{0.6, 0.0, ec::Side::Right, 0.0, kPi / 2, false},
        // Front overlaps (y - T < -L1): bound = +90° pointing away.
        BoundCase{-1.1, 0.0, ec::Side::Right, kPi / 2, kPi / 2, true},
        // Curving towards the robot tightens the bound by a (Eq. 26).
        BoundCase{1.5, 0.25, ec::Side::Right,
                  -std::asin((1.5 - 0.6 - (1 - std::cos(std::atan(0.4))) / 0.25) / 1.6), kPi / 2,
                  false}));

TEST(ClampHeading, IsEquation27OnTheBodyHeading) {
  ec::CollisionBounds b;
  b.right = deg2rad(-20);
  b.left = deg2rad(30);
  // inside: untouched
  EXPECT_EQ(ec::clamp_heading(deg2rad(10), 0.0, b).clamp, 0);
  EXPECT_NEAR(ec::clamp_heading(deg2rad(10), 0.0, b).theta_d, deg2rad(10), 1e-12);
  // xi = theta_d_raw - delta_R above the left bound -> left bound + delta_R
  const auto hi = ec::clamp_heading(deg2rad(40), deg2rad(5), b);
  EXPECT_EQ(hi.clamp, +1);
  EXPECT_NEAR(hi.theta_d, deg2rad(35), 1e-12);
  const auto lo = ec::clamp_heading(deg2rad(-30), deg2rad(-5), b);
  EXPECT_EQ(lo.clamp, -1);
  EXPECT_NEAR(lo.theta_d, deg2rad(-25), 1e-12);
  // the rear angle alone can move xi across a bound
  EXPECT_EQ(ec::clamp_heading(deg2rad(25), deg2rad(-10), b).clamp, +1);
}

struct SpeedCase {
  double diff_deg, expected;
};
class SpeedProfileTable : public ::testing::TestWithParam<SpeedCase> {};
TEST_P(SpeedProfileTable, IsContinuousAndZeroBeyondThreshold) {
  const ec::SpeedProfile p{deg2rad(30), 0.5};
  const auto c = GetParam();
  EXPECT_NEAR(ec::speed_factor(deg2rad(c.diff_deg), 0.0, p), c.expected, 1e-12);
  EXPECT_NEAR(ec::speed_factor(deg2rad(-c.diff_deg), 0.0, p), c.expected, 1e-12);
}
INSTANTIATE_TEST_SUITE_P(Table, SpeedProfileTable,
                         ::testing::Values(SpeedCase{0, 1.0}, SpeedCase{15, 1.0},
                                           SpeedCase{22.5, 0.5}, SpeedCase{30, 0.0},
                                           SpeedCase{90, 0.0}, SpeedCase{180, 0.0}));

TEST(SpeedProfile, UsesTheWrappedDifferenceAndHasNoJumps) {
  const ec::SpeedProfile p{deg2rad(30), 0.5};
  // 179° and -179° are 2° apart
  EXPECT_DOUBLE_EQ(ec::speed_factor(deg2rad(179), deg2rad(-179), p), 1.0);
  double prev = ec::speed_factor(0.0, 0.0, p);
  for (double d = 0.0; d <= 40.0; d += 0.01) {
    const double v = ec::speed_factor(deg2rad(d), 0.0, p);
    EXPECT_LE(std::abs(v - prev), 0.01);
    EXPECT_LE(v, prev + 1e-15);  // non-increasing
    prev = v;
  }
}

TEST(SkidYawRate, IsEquationTenAndCancelsTheCurvatureTerm) {
  const double k = -5.0, theta = deg2rad(20), theta_d = deg2rad(-5), c = 0.2, v = 0.8, a = 0.9;
  const double e = std::tan(theta) - std::tan(theta_d);
  const double paper = k * e * std::cos(theta) * std::cos(theta) + c * v * std::cos(theta) / a;
  const double u = ec::skid_yaw_rate(theta, theta_d, c, v, a, k);
  EXPECT_NEAR(u, paper, 1e-12);
  // Eq. (9) with Eq. (10): d/dt e_theta = k e_theta
  const double e_dot = (u - c * v * std::cos(theta) / a) / (std::cos(theta) * std::cos(theta));
  EXPECT_NEAR(e_dot, k * e, 1e-12);
  // finite and zero feedback at 90°
  EXPECT_NEAR(ec::skid_yaw_rate(kPi / 2, 0.0, 0.0, 0.0, 1.0, k), 0.0, 1e-12);
}

TEST(FrontSteering, ImposesEquation18ThroughTheKinematics) {
  // Through Eq. (3) and (4), Eq. (17) must give d/ds tan(theta2) = k e_theta.
  const double L = 1.2, k = -5.0;
  for (double theta2 : {deg2rad(-40), deg2rad(-3), 0.0, deg2rad(12), deg2rad(50)}) {
    for (double delta_r : {0.0, deg2rad(8), deg2rad(-15)}) {
      for (double c : {0.0, 0.05, -0.2}) {
        const double theta_d = deg2rad(7), y = -1.5, alpha = 1.0 - y * c, v = 1.3;
        const double df = ec::front_steering(theta2, theta_d, c, alpha, delta_r, L, k);
        const double u = ec::implied_yaw_rate(v, df, delta_r, L);
        const double theta2_prime = u * alpha / (v * std::cos(theta2)) - c;  // Eq. (4), delta_r' = 0
        const double d_tan = theta2_prime / (std::cos(theta2) * std::cos(theta2));
        EXPECT_NEAR(d_tan, k * (std::tan(theta2) - std::tan(theta_d)), 1e-9)
            << theta2 << " " << delta_r << " " << c;
      }
    }
  }
}

TEST(FrontSteering, CarLikeOnStraightWithNoErrorIsZero) {
  EXPECT_NEAR(ec::front_steering(0.0, 0.0, 0.0, 1.0, 0.0, 1.0, -5.0), 0.0, 1e-15);
  // steady turn on a circle of radius R at the path: delta = atan(L c)
  EXPECT_NEAR(ec::front_steering(0.0, 0.0, 0.1, 1.0, 0.0, 1.0, -5.0), std::atan(0.1), 1e-12);
}

TEST(RearReference, SwitchesAtThresholdOrBlendsSmoothly) {
  ec::RearSwitch hard{deg2rad(15), false, deg2rad(6)};
  EXPECT_DOUBLE_EQ(ec::rear_reference(deg2rad(14.9), hard), 0.0);
  EXPECT_DOUBLE_EQ(ec::rear_reference(deg2rad(-15.1), hard), deg2rad(-15.1));
  ec::RearSwitch smooth{deg2rad(15), true, deg2rad(6)};
  EXPECT_DOUBLE_EQ(ec::rear_reference(deg2rad(11.9), smooth), 0.0);
  EXPECT_DOUBLE_EQ(ec::rear_reference(deg2rad(18.1), smooth), deg2rad(18.1));
  EXPECT_NEAR(ec::rear_reference(deg2rad(15), smooth), 0.5 * deg2rad(15), 1e-12);
  double prev = 0.0;
  for (double d = 0; d < 30; d += 0.01) {
    const double r = ec::rear_reference(deg2rad(d), smooth);
    EXPECT_LT(std::abs(r - prev), deg2rad(0.1));
    prev = r;
  }
}

TEST(RearSteering, GivesEquation23) {
  // With delta_R from Eq. (22) and e_theta' = k_theta e_theta, e_r' = k_r e_r.
  const double k_r = -3.0, k_t = -5.0;
  for (double theta : {deg2rad(-10), deg2rad(4), deg2rad(20)}) {
    for (double theta_d : {deg2rad(-12), 0.0, deg2rad(6)}) {
      const double theta_r = 0.0;
      const double dr = ec::rear_steering(theta, theta_d, theta_r, k_r, k_t);
      const double e_theta = std::tan(theta + dr) - std::tan(theta_d);
      const double e_r = std::tan(theta) - std::tan(theta_r);
      EXPECT_NEAR(k_t * e_theta, k_r * e_r, 1e-12);
    }
  }
}

TEST(FallbackTurn, AvoidsFacingTheStructureForMovingRobots) {
  // 120° with the row on the left: the short way (clockwise) passes +90°.
  const double t = ec::fallback_turn(deg2rad(120), 0.0, ec::Side::Left, true);
  EXPECT_NEAR(t, deg2rad(240), 1e-12);
  EXPECT_NEAR(ec::fallback_turn(deg2rad(120), 0.0, ec::Side::Left, false), deg2rad(-120), 1e-12);
  // With the row on the right the short way is safe.
  EXPECT_NEAR(ec::fallback_turn(deg2rad(120), 0.0, ec::Side::Right, true), deg2rad(-120), 1e-12);
}
