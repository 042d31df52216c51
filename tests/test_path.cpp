// Path2: arc-length curves and their Frenet projection, on cases with exact answers.
#include <cmath>

#include <gtest/gtest.h>

#include "edgetrack/control/laws.hpp"
#include "edgetrack/data/closed_loop.hpp"
#include "edgetrack/data/path.hpp"

namespace ed = edgetrack::data;
namespace ec = edgetrack::control;

TEST(Path2, ProjectsOntoALineExactly) {
  const auto p = ed::Path2::from_segments({1.0, 2.0, 0.5}, {{30.0, 0.0, 0.0}});
  EXPECT_NEAR(p.length(), 30.0, 1e-9);
  const ed::Pose2 q = p.pose_at(12.0, -1.5, 0.2);
  const auto proj = p.project(q);
  EXPECT_TRUE(proj.inside);
  EXPECT_NEAR(proj.state.s, 12.0, 1e-9);
  EXPECT_NEAR(proj.state.y, -1.5, 1e-9);
  EXPECT_NEAR(proj.state.theta, 0.2, 1e-9);
  EXPECT_NEAR(proj.state.curvature, 0.0, 1e-12);
}

TEST(Path2, ProjectsOntoACircleWithMicrometreError) {
  const double r = 5.0;
  const auto p = ed::Path2::from_segments({0, 0, 0}, {{20.0, 1.0 / r, 1.0 / r}});
  // Analytic circle: centre (0, r). A point at angle phi, distance rho from the centre.
  for (double phi : {0.3, 1.0, 2.5}) {
    for (double rho : {3.0, 6.5}) {
      const double x = rho * std::sin(phi), y = r - rho * std::cos(phi);
      const auto proj = p.project({x, y, phi + 0.1});
      EXPECT_NEAR(proj.state.s, r * phi, 1e-4);
      EXPECT_NEAR(proj.state.y, r - rho, 1e-5);  // inside the left turn: y > 0
      EXPECT_NEAR(proj.state.theta, 0.1, 1e-4);
      EXPECT_NEAR(proj.state.curvature, 1.0 / r, 1e-9);
    }
  }
}

TEST(Path2, ClothoidHeadingIsQuadraticInS) {
  const double len = 10.0, c1 = 0.2;
  const auto p = ed::Path2::from_segments({0, 0, 0}, {{len, 0.0, c1}});
  for (double s : {0.0, 2.5, 7.0, 10.0}) {
    EXPECT_NEAR(p.heading(s), 0.5 * c1 * s * s / len, 1e-6);
    EXPECT_NEAR(p.curvature(s), c1 * s / len, 1e-6);
  }
}

TEST(Path2, FromPointsRecoversACircle) {
  std::vector<Eigen::Vector2d> pts;
  const double r = 10.0;
  for (int i = 0; i <= 200; ++i) {
    const double a = i * 0.01;
    pts.emplace_back(r * std::sin(a), r - r * std::cos(a));
  }
  const auto p = ed::Path2::from_points(pts);
  EXPECT_NEAR(p.length(), 2.0 * r, 1e-3);
  EXPECT_NEAR(p.curvature(10.0), 0.1, 1e-4);
  EXPECT_THROW(ed::Path2::from_points({Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)}),
               std::invalid_argument);
}

TEST(Path2, HintKeepsTheProjectionOnTheRightLobe) {
  // A circle covered twice: without a hint either lap is closest; with it,
  // the lap near the hint wins.
  const auto p = ed::Path2::from_segments({0, 0, 0}, {{2 * 2 * ec::kPi * 3.0, 1.0 / 3.0, 1.0 / 3.0}});
  const ed::Pose2 q = p.pose_at(25.0, 0.2);
  EXPECT_NEAR(p.project(q, 25.0).state.s, 25.0, 1e-3);
  EXPECT_NEAR(p.project(q, 25.0 - 2 * ec::kPi * 3.0).state.s, 25.0 - 2 * ec::kPi * 3.0, 1e-3);
}

TEST(ReferencePaths, CornerTurnsNinetyDegrees) {
  for (auto side : {ec::Side::Left, ec::Side::Right}) {
    const auto concave = ed::reference_path(ed::PathKind::Corner, side, {5.0, 60.0, 1});
    const auto convex = ed::reference_path(ed::PathKind::CornerConvex, side, {5.0, 60.0, 1});
    const double turn = side == ec::Side::Right ? 1.0 : -1.0;  // concave: away from the structure
    EXPECT_NEAR(concave.heading(concave.length()), turn * ec::kPi / 2, 1e-6);
    EXPECT_NEAR(convex.heading(convex.length()), -turn * ec::kPi / 2, 1e-6);
  }
  EXPECT_THROW(ed::path_kind_from_string("zigzag"), std::invalid_argument);
}

TEST(Path2, FromSamplesKeepsAnalyticHeadingAndCurvature) {
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> h, c;
  const double r = 8.0;
  for (int i = 0; i <= 400; ++i) {
    const double a = i * 0.005;  // heading wraps nowhere here, but is unwrapped anyway
    pts.emplace_back(r * std::sin(a), r - r * std::cos(a));
    h.push_back(ec::wrap_angle(a));
    c.push_back(1.0 / r);
  }
  const auto p = ed::Path2::from_samples(pts, h, c);
  const auto proj = p.project(p.pose_at(6.0, -1.0, 0.05));
  EXPECT_NEAR(proj.state.s, 6.0, 1e-4);
  EXPECT_NEAR(proj.state.y, -1.0, 1e-5);
  EXPECT_NEAR(proj.state.curvature, 1.0 / r, 1e-12);
  EXPECT_THROW(ed::Path2::from_samples(pts, h, {}), std::invalid_argument);
}
